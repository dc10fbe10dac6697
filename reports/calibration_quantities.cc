#include "reports/calibration_quantities.h"

#include <sstream>
#include <stdexcept>

#include "reports/paper_numbers.h"

namespace warmstart::reports::calibration {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

BandDefinition MakeBand(const char* key, const char* applies_to, const std::string& rule,
                        bool from_issue, BandKind kind, double width) {
  BandDefinition b;
  b.rule = {key, applies_to, rule, from_issue};
  b.kind = kind;
  b.width = width;
  return b;
}

BandDefinition Absolute(const char* key, const char* applies_to, double width, bool from_issue) {
  return MakeBand(key, applies_to, "|here - paper| <= " + Number(width), from_issue,
                  BandKind::kAbsolute, width);
}

// An absolute band on a relative change, stated in percentage points.
BandDefinition PercentagePoints(const char* key, const char* applies_to, double width,
                                bool from_issue) {
  return MakeBand(key, applies_to,
                  "within +-" + Number(100 * width) + " percentage points of the paper's change",
                  from_issue, BandKind::kAbsolute, width);
}

BandDefinition Relative(const char* key, const char* applies_to, double width, bool from_issue) {
  return MakeBand(key, applies_to, "within +-" + Number(100 * width) + "% of the paper's",
                  from_issue, BandKind::kRelative, width);
}

BandDefinition Factor(const char* key, const char* applies_to, double factor, bool from_issue) {
  return MakeBand(key, applies_to,
                  "paper / " + Number(factor) + " <= here <= paper x " + Number(factor), from_issue,
                  BandKind::kFactor, factor);
}

BandDefinition Between(const char* key, const char* applies_to, double low, double high,
                       bool from_issue) {
  BandDefinition b = MakeBand(key, applies_to, Number(low) + " <= here <= " + Number(high),
                              from_issue, BandKind::kFixed, 0);
  b.low = low;
  b.high = high;
  return b;
}

QuantityDefinition Quantity(const char* key, const char* label, const char* band, bool tracking,
                            int digits, double (*value)(const SceneValues&)) {
  QuantityDefinition q;
  q.quantity = {key, label, band, tracking};
  q.digits = digits;
  q.value = value;
  return q;
}

double Ratio(double numerator, double denominator) {
  return denominator != 0 ? numerator / denominator : kNaN;
}

}  // namespace

// The issue's bands, then those it leaves open (chosen here: NEO's changes, cost).
const std::vector<BandDefinition>& BandDefinitions() {
  static const std::vector<BandDefinition> bands = {
      Absolute("success_rate", "Baseline success rate", 0.15, true),
      Relative("iterations_per_replan", "Baseline iterations per replan", 0.30, true),
      Factor("rmse", "position and velocity RMSE", 1.5, true),
      Between("rmse_ratio", "RMSE ratio dTf=0 / dTf=1", 1.5, 2.5, true),
      PercentagePoints("neo_change", "NEO's changes of iterations and replanning time vs Baseline",
                       0.10, false),
      Relative("trajectory_cost", "Baseline trajectory cost", 0.30, false),
  };
  return bands;
}

const BandDefinition& BandNamed(const std::string& key) {
  for (const auto& b : BandDefinitions()) {
    if (b.rule.key == key) return b;
  }
  throw std::logic_error("calibration table: no band \"" + key + "\"");
}

CalibrationBand BandAround(const BandDefinition& b, double paper) {
  switch (b.kind) {
    case BandKind::kAbsolute:
      return {paper - b.width, paper + b.width};
    case BandKind::kRelative:
      return {paper * (1 - b.width), paper * (1 + b.width)};
    case BandKind::kFactor:
      return {paper / b.width, paper * b.width};
    case BandKind::kFixed:
      break;
  }
  return {b.low, b.high};
}

// The rows of a scene, in order: the planning sweeps' quantities, then the latency sweeps'.
const std::vector<QuantityDefinition>& QuantityDefinitions() {
  using V = const SceneValues&;
  static const std::vector<QuantityDefinition> quantities = {
      Quantity("baseline_success_rate", "Baseline success rate", "success_rate", false, 2,
               [](V v) { return v.success_rate; }),
      Quantity("baseline_iterations_per_replan", "Baseline iterations per replan",
               "iterations_per_replan", false, 2, [](V v) { return v.iterations; }),
      Quantity("neo_iteration_change", "NEO iterations vs Baseline", "neo_change", false, kPercent,
               [](V v) { return v.iteration_change; }),
      Quantity("neo_replan_time_change", "NEO replanning time vs Baseline", "neo_change", false,
               kPercent, [](V v) { return v.replan_time_change; }),
      Quantity("baseline_trajectory_cost", "Baseline trajectory cost", "trajectory_cost", false, 1,
               [](V v) { return v.trajectory_cost; }),
      Quantity("position_rmse_without_m", "Position RMSE, dTf=0 (m)", "rmse", true, 3,
               [](V v) { return v.position_rmse_without_m; }),
      Quantity("position_rmse_with_m", "Position RMSE, dTf=1 (m)", "rmse", true, 3,
               [](V v) { return v.position_rmse_with_m; }),
      Quantity("velocity_rmse_without_mps", "Velocity RMSE, dTf=0 (m/s)", "rmse", true, 3,
               [](V v) { return v.velocity_rmse_without_mps; }),
      Quantity("velocity_rmse_with_mps", "Velocity RMSE, dTf=1 (m/s)", "rmse", true, 3,
               [](V v) { return v.velocity_rmse_with_mps; }),
      Quantity("position_rmse_ratio", "Position RMSE ratio dTf=0 / dTf=1", "rmse_ratio", true, 2,
               [](V v) { return Ratio(v.position_rmse_without_m, v.position_rmse_with_m); }),
      Quantity("velocity_rmse_ratio", "Velocity RMSE ratio dTf=0 / dTf=1", "rmse_ratio", true, 2,
               [](V v) { return Ratio(v.velocity_rmse_without_mps, v.velocity_rmse_with_mps); }),
  };
  return quantities;
}

const QuantityDefinition& QuantityNamed(const std::string& key) {
  for (const auto& q : QuantityDefinitions()) {
    if (q.quantity.key == key) return q;
  }
  throw std::logic_error("calibration table: no quantity \"" + key + "\"");
}

SceneValues PaperValues(const std::string& scene) {
  SceneValues v;
  if (const PaperPlanningScene* p = FindPaperPlanningScene(scene)) {
    v.success_rate = p->baseline_success_rate;
    v.iterations = p->baseline_iterations;
    v.trajectory_cost = p->baseline_trajectory_cost;
    v.iteration_change = p->neo_iterations / p->baseline_iterations - 1;
    v.replan_time_change = p->neo_replan_time_s / p->baseline_replan_time_s - 1;
  }
  if (const PaperTrackingScene* t = FindPaperTrackingScene(scene)) {
    v.position_rmse_without_m = t->position_rmse_without_m;
    v.position_rmse_with_m = t->position_rmse_with_m;
    v.velocity_rmse_without_mps = t->velocity_rmse_without_mps;
    v.velocity_rmse_with_mps = t->velocity_rmse_with_mps;
  }
  return v;
}

}  // namespace warmstart::reports::calibration
