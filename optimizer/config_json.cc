#include "optimizer/config_json.h"

namespace warmstart::optimizer {
namespace {

const std::vector<std::string> kPenaltyNames = {"cubic", "smoothed_l1"};
const std::vector<std::string> kLineSearchNames = {"bracketing", "backtracking_armijo",
                                                   "backtracking_wolfe", "nocedal_wright"};

LineSearchKind LineSearchFromName(const std::string& name) {
  if (name == "backtracking_armijo") return LineSearchKind::kBacktrackingArmijo;
  if (name == "backtracking_wolfe") return LineSearchKind::kBacktrackingWolfe;
  if (name == "nocedal_wright") return LineSearchKind::kNocedalWright;
  return LineSearchKind::kBracketing;
}

}  // namespace

OptimizerConfig OptimizerConfigFromJson(JsonObjectReader r, const OptimizerConfig& base) {
  OptimizerConfig c = base;
  CostConfig& cost = c.cost;
  cost.weight_effort = r.NonNegativeNumber("weight_effort", cost.weight_effort);
  cost.weight_time = r.NonNegativeNumber("weight_time", cost.weight_time);
  cost.weight_obstacle = r.NonNegativeNumber("weight_obstacle", cost.weight_obstacle);
  cost.weight_dynamics = r.NonNegativeNumber("weight_dynamics", cost.weight_dynamics);
  cost.safe_distance_m = r.NonNegativeNumber("safe_distance_m", cost.safe_distance_m);
  cost.max_speed_mps = r.PositiveNumber("max_speed_mps", cost.max_speed_mps);
  cost.max_acceleration_mps2 =
      r.NonNegativeNumber("max_acceleration_mps2", cost.max_acceleration_mps2);
  cost.samples_per_piece = r.Integer("samples_per_piece", cost.samples_per_piece);
  if (cost.samples_per_piece < 1) r.Fail("samples_per_piece", "an integer >= 1", cost.samples_per_piece);
  cost.penalty = r.Choice("penalty", kPenaltyNames,
                          cost.penalty == PenaltyKind::kCubic ? "cubic" : "smoothed_l1") == "cubic"
                     ? PenaltyKind::kCubic
                     : PenaltyKind::kSmoothedL1;
  cost.smoothing = r.PositiveNumber("smoothing", cost.smoothing);

  c.time_map.min_s = r.PositiveNumber("min_piece_duration_s", c.time_map.min_s);
  c.time_map.max_s = r.PositiveNumber("max_piece_duration_s", c.time_map.max_s);
  if (!(c.time_map.max_s > c.time_map.min_s)) {
    r.Fail("max_piece_duration_s", "a number > min_piece_duration_s (" +
                                       std::to_string(c.time_map.min_s) + ")",
           c.time_map.max_s);
  }

  SolverConfig& s = c.solver;
  s.max_iterations = r.Integer("max_iterations", s.max_iterations);
  if (s.max_iterations < 1) r.Fail("max_iterations", "an integer >= 1", s.max_iterations);
  s.gradient_tolerance = r.PositiveNumber("gradient_tolerance", s.gradient_tolerance);
  s.relative_cost_tolerance =
      r.NonNegativeNumber("relative_cost_tolerance", s.relative_cost_tolerance);
  s.past = r.Integer("past", s.past);
  if (s.past < 0) r.Fail("past", "an integer >= 0", s.past);
  s.memory = r.Integer("memory", s.memory);
  if (s.memory < 1) r.Fail("memory", "an integer >= 1", s.memory);
  s.max_line_search = r.Integer("max_line_search", s.max_line_search);
  if (s.max_line_search < 1) r.Fail("max_line_search", "an integer >= 1", s.max_line_search);
  s.line_search = LineSearchFromName(r.Choice("line_search", kLineSearchNames,
                                              ToString(s.line_search)));
  c.optimize_durations = r.Bool("optimize_durations", c.optimize_durations);
  r.ExpectNoUnknownKeys();
  return c;
}

nlohmann::json ToJson(const OptimizerConfig& c) {
  return {
      {"weight_effort", c.cost.weight_effort},
      {"weight_time", c.cost.weight_time},
      {"weight_obstacle", c.cost.weight_obstacle},
      {"weight_dynamics", c.cost.weight_dynamics},
      {"safe_distance_m", c.cost.safe_distance_m},
      {"max_speed_mps", c.cost.max_speed_mps},
      {"max_acceleration_mps2", c.cost.max_acceleration_mps2},
      {"samples_per_piece", c.cost.samples_per_piece},
      {"penalty", c.cost.penalty == PenaltyKind::kCubic ? "cubic" : "smoothed_l1"},
      {"smoothing", c.cost.smoothing},
      {"min_piece_duration_s", c.time_map.min_s},
      {"max_piece_duration_s", c.time_map.max_s},
      {"max_iterations", c.solver.max_iterations},
      {"gradient_tolerance", c.solver.gradient_tolerance},
      {"relative_cost_tolerance", c.solver.relative_cost_tolerance},
      {"past", c.solver.past},
      {"memory", c.solver.memory},
      {"max_line_search", c.solver.max_line_search},
      {"line_search", ToString(c.solver.line_search)},
      {"optimize_durations", c.optimize_durations},
  };
}

nlohmann::json ToJson(const CostTerms& t) {
  return {{"total", t.total},
          {"effort", t.effort},
          {"time_s", t.time_s},
          {"obstacle", t.obstacle},
          {"dynamics", t.dynamics}};
}

nlohmann::json ToJson(const SolveStats& s) {
  return {{"status", ToString(s.status)},
          {"message", s.message},
          {"iterations", s.iterations},
          {"evaluations", s.evaluations},
          {"wall_time_ms", s.wall_time_ms},
          {"cpu_time_ms", s.cpu_time_ms},
          {"clamped_durations", s.clamped_durations},
          {"non_finite_evaluations", s.non_finite_evaluations},
          {"initial_cost", ToJson(s.initial)},
          {"final_cost", ToJson(s.final)}};
}

}  // namespace warmstart::optimizer
