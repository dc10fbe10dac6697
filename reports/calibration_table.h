#pragma once

// The calibration table: the paper's absolute numbers (reports/paper_numbers.h) beside this
// project's, per scene and flight profile, each with a band around the paper's value and a
// verdict. It reads flight records of planning sweeps (Baseline and NEO) and of latency sweeps
// (NEO without and with the foreseeing horizon); a record's planner label says which.

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace warmstart::reports {

struct CalibrationOptions {
  // Planning sweeps: the paper's Baseline and NEO.
  std::string reference = "Baseline";
  std::string candidate = "NEO";
  // Latency sweeps: NEO with dTf = 0 s and with dTf = 1 s.
  std::string tracking_without = "NEO dTf=0";
  std::string tracking_with = "NEO dTf=1";
  std::string metric = "reference";      // the trajectory-cost metric (CostKeyOfMetric)
  std::vector<std::string> directories;  // where the runs were read from, for error messages
};

// The profile of records whose config has no flight.profile.
inline constexpr char kDefaultProfile[] = "default";

// A band of values, edges included.
struct CalibrationBand {
  double low = std::numeric_limits<double>::quiet_NaN();
  double high = std::numeric_limits<double>::quiet_NaN();
  bool Contains(double value) const;
};

enum class CalibrationVerdict { kInBand, kOutside, kNotAvailable };
const char* VerdictName(CalibrationVerdict verdict);  // "in band", "outside", "n/a"

// How a band is drawn around the paper's value, as the caption and the JSON state it.
struct CalibrationBandRule {
  std::string key;         // "success_rate", "iterations_per_replan", "neo_change", ...
  std::string applies_to;  // "Baseline success rate"
  std::string rule;        // "|here - paper| <= 0.15"
  bool from_issue = true;  // false: chosen here, the issue sets no band for it
};

struct CalibrationQuantity {
  std::string key;        // "baseline_success_rate", "position_rmse_ratio", ...
  std::string label;      // "Baseline success rate"
  std::string band;       // a CalibrationBandRule key
  bool tracking = false;  // from the latency sweeps (the paper has it for poles, forest, bricks)
};

struct CalibrationValue {
  double value = std::numeric_limits<double>::quiet_NaN();
  CalibrationVerdict verdict = CalibrationVerdict::kNotAvailable;
};

struct CalibrationCell {
  std::string scene, quantity;  // quantity: a CalibrationQuantity key
  double paper = 0;
  CalibrationBand band;
  std::map<std::string, CalibrationValue> values;  // by profile; every profile has one
};

// The records of one flight profile that feed the table.
struct CalibrationProfile {
  std::string name;  // config.flight.profile, kDefaultProfile without one
  int planning_flights = 0, tracking_flights = 0;
  std::vector<std::string> vehicle_models;  // config.vehicle.model ("ideal" without), first seen
  int inside = 0;                           // cells inside their band
  int judged = 0;                           // cells with a value (n/a ones are not counted)
};

struct CalibrationTable {
  CalibrationOptions options;
  std::vector<CalibrationBandRule> bands;
  std::vector<CalibrationQuantity> quantities;
  std::vector<CalibrationProfile> profiles;  // in first-seen order
  // The paper's scenes in its order, each with the quantities the paper has a number for.
  std::vector<CalibrationCell> cells;
  const CalibrationCell* Find(const std::string& scene, const std::string& quantity) const;
  const CalibrationProfile* FindProfile(const std::string& name) const;
};

// Per profile and paper scene, from warmstart.flight/1 records:
//   from the records labelled options.reference / options.candidate (BuildPlanningTable): the
//   reference's success rate, iterations per replan and trajectory cost (means over successful
//   flights), the candidate's relative change of iterations and of replanning time against the
//   reference (over the flights both completed);
//   from the records labelled options.tracking_without / options.tracking_with (TrackingJson):
//   position and velocity RMSE of each (means over the scene's flights) and their
//   without / with ratios.
// Records of other labels or of scenes the paper has no number for are left out; a cell without
// records is n/a. InputError (naming options.directories and the labels) when no record is
// left, or when two of the labels are the same.
CalibrationTable BuildCalibrationTable(const std::vector<nlohmann::json>& runs,
                                       const CalibrationOptions& options);

std::string CalibrationMarkdown(const CalibrationTable& table);
nlohmann::json CalibrationJson(const CalibrationTable& table);

}  // namespace warmstart::reports
