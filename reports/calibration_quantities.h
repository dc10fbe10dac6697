#pragma once

// The rows and bands of the calibration table (reports/calibration_table.h): the quantities it
// compares with the paper, the paper's value of each per scene (reports/paper_numbers.h), and
// how a band is drawn around that value. Private to warmstart_reports.

#include <limits>
#include <string>
#include <vector>

#include "reports/calibration_table.h"

namespace warmstart::reports::calibration {

// The paper's or this project's values of one scene, NaN where there are none.
struct SceneValues {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double success_rate = kNaN, iterations = kNaN, trajectory_cost = kNaN;
  double iteration_change = kNaN, replan_time_change = kNaN;  // NEO / Baseline - 1
  double position_rmse_without_m = kNaN, position_rmse_with_m = kNaN;
  double velocity_rmse_without_mps = kNaN, velocity_rmse_with_mps = kNaN;
};

enum class BandKind {
  kAbsolute,  // paper +- width
  kRelative,  // paper x (1 -+ width)
  kFactor,    // paper / width .. paper x width
  kFixed,     // low .. high, whatever the paper's value
};

struct BandDefinition {
  CalibrationBandRule rule;
  BandKind kind = BandKind::kFixed;
  double width = 0, low = 0, high = 0;
};

// The bands, then those it leaves open (chosen here: NEO's changes, cost).
const std::vector<BandDefinition>& BandDefinitions();
const BandDefinition& BandNamed(const std::string& key);  // std::logic_error for an unknown key
CalibrationBand BandAround(const BandDefinition& b, double paper);

struct QuantityDefinition {
  CalibrationQuantity quantity;
  int digits = 2;  // decimals in Markdown; kPercent: a signed percentage
  double (*value)(const SceneValues&) = nullptr;
};

constexpr int kPercent = -1;

// The rows of a scene, in order: the planning sweeps' quantities, then the latency sweeps'.
const std::vector<QuantityDefinition>& QuantityDefinitions();
const QuantityDefinition& QuantityNamed(const std::string& key);  // std::logic_error if unknown

SceneValues PaperValues(const std::string& scene);  // NaN where the paper has no number

}  // namespace warmstart::reports::calibration
