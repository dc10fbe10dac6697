// libFuzzer target: warmstart.sweep/1 JSON (sweep::SweepConfigFromJson), as `warmstart sweep`
// reads a sweep file, then the resolved config, its hash and (for small sweeps) the expanded
// runs. The sweep is read as a file of a scratch directory (relative world files point there).

#include "benchmarks/sweep/sweep_config.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string source = warmstart::fuzz::ScratchDir() + "/sweep.json";
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = nlohmann::json::parse(data, data + size);
    const warmstart::sweep::SweepConfig config =
        warmstart::sweep::SweepConfigFromJson(json, source);
    (void)warmstart::sweep::ToJson(config).dump();
    (void)warmstart::sweep::ConfigHash(config);
    const double runs = static_cast<double>(config.scenes.size()) * config.world_seeds.size() *
                        config.runs_per_cell * config.planners.size();
    if (runs <= 10000) (void)warmstart::sweep::ExpandRuns(config);
  });
  return 0;
}
