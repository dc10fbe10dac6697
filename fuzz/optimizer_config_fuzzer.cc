// libFuzzer target: optimizer overrides (optimizer::OptimizerConfigFromJson), as a problem
// file's "optimizer" object is read by `warmstart solve`, then the resolved config.

#include "fuzz/fuzz_support.h"
#include "optimizer/config_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = nlohmann::json::parse(data, data + size);
    const warmstart::optimizer::OptimizerConfig config =
        warmstart::optimizer::OptimizerConfigFromJson(
            warmstart::JsonObjectReader(json, "problem.json", "optimizer"), {});
    (void)warmstart::optimizer::ToJson(config).dump();
  });
  return 0;
}
