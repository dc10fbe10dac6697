#include "optimizer/config_json.h"

namespace warmstart::optimizer {

OptimizerConfig OptimizerConfigFromJson(JsonObjectReader reader, const OptimizerConfig& base) {
  OptimizerConfig config = base;
  ApplyJson(std::move(reader), &config);
  return config;
}

nlohmann::json ToJson(const OptimizerConfig& config) { return WriteJson(config); }

nlohmann::json ToJson(const CostTerms& t) {
  return {{"total", t.total},
          {"effort", t.effort},
          {"time_s", t.time_s},
          {"obstacle", t.obstacle},
          {"dynamics", t.dynamics}};
}

nlohmann::json ToJson(const SolveStats& s) {
  return {{"status", ToString(s.status)},
          {"stop_reason", ToString(s.stop_reason)},
          {"message", s.message},
          {"iterations", s.iterations},
          {"evaluations", s.evaluations},
          {"wall_time_ms", s.wall_ms},
          {"cpu_time_ms", s.cpu_ms},
          {"clamped_durations", s.clamped_durations},
          {"non_finite_evaluations", s.non_finite_evaluations},
          {"initial_cost", ToJson(s.initial)},
          {"final_cost", ToJson(s.final)}};
}

}  // namespace warmstart::optimizer
