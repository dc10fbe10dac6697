// libFuzzer target: the flight config (sim::FlightConfigFromJson) plus `--set section.key=value`
// overrides (sim::ApplyOverrides), in the order `warmstart fly --config FILE --set ...` applies
// them. Input: the config file's text, then one override per NUL-separated part; an empty first
// part means no config file.

#include "fuzz/fuzz_support.h"
#include "sim/flight_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> parts = warmstart::fuzz::SplitAtNul(data, size);
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    warmstart::sim::FlightConfig config;
    if (!parts.front().empty()) {
      config =
          warmstart::sim::FlightConfigFromJson(nlohmann::json::parse(parts.front()), "flight.json");
    }
    parts.erase(parts.begin());
    warmstart::sim::ApplyOverrides(parts, &config);
    (void)warmstart::sim::ToJson(config).dump();
  });
  return 0;
}
