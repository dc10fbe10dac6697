// libFuzzer target: warmstart.problem/1 JSON (worlds::ProblemFromJson), read the way
// `warmstart solve` reads it: the problem, its optimizer overrides, the guess's duration bounds.
// The problem is read as a file of a scratch directory, so a relative world_file fails to load.

#include "fuzz/fuzz_support.h"
#include "optimizer/config_json.h"
#include "worlds/problem_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = warmstart::fuzz::ScratchDir();
  warmstart::fuzz::ExpectOnlyInputErrors([&] {
    const nlohmann::json json = nlohmann::json::parse(data, data + size);
    const warmstart::worlds::ProblemFile problem =
        warmstart::worlds::ProblemFromJson(json, dir + "/problem.json", dir);
    const warmstart::optimizer::OptimizerConfig config =
        warmstart::optimizer::OptimizerConfigFromJson(
            warmstart::JsonObjectReader(problem.optimizer_overrides, problem.source, "optimizer"),
            {});
    warmstart::worlds::CheckGuessDurations(problem, config.time_map.min_s, config.time_map.max_s);
  });
  return 0;
}
