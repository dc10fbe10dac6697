#include "reports/calibration_table.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "reports/calibration_quantities.h"
#include "reports/number_format.h"
#include "reports/paper_numbers.h"
#include "reports/planning_table.h"
#include "reports/run_records.h"
#include "reports/tracking_table.h"

namespace warmstart::reports {
namespace {

using namespace calibration;  // the table's rows and bands (reports/calibration_quantities.h)

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// record[key] when it is a string, else "".
std::string StringField(const nlohmann::json& record, const char* key) {
  const auto it = record.find(key);
  return it != record.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// config[section][key] when it is a string, else `fallback`.
std::string ConfigString(const nlohmann::json& config, const char* section, const char* key,
                         const std::string& fallback) {
  const auto s = config.find(section);
  if (s == config.end()) return fallback;
  const std::string value = StringField(*s, key);
  return value.empty() ? fallback : value;
}

// The record's resolved flight config, nullptr for a record the sweep runner made (the run
// threw, crashed or timed out), which has none.
const nlohmann::json* ConfigOf(const nlohmann::json& record) {
  const auto it = record.find("config");
  return it != record.end() && it->is_object() ? &*it : nullptr;
}

// config.flight.profile, kDefaultProfile without one ("default/<model>" when the vehicle is not
// the ideal one, so that vehicles are never pooled); "" for a record without its config.
std::string StatedProfile(const nlohmann::json& record) {
  const nlohmann::json* config = ConfigOf(record);
  if (config == nullptr) return "";
  const std::string profile = ConfigString(*config, "flight", "profile", kDefaultProfile);
  const std::string model = ConfigString(*config, "vehicle", "model", "ideal");
  return profile == kDefaultProfile && model != "ideal" ? profile + "/" + model : profile;
}

// The profile of each record. A record without its config takes the profile of the records of
// the same sweep config (config_hash), so that a profile's crashed runs count against it.
std::vector<std::string> ProfilesOf(const std::vector<nlohmann::json>& runs) {
  std::map<std::string, std::string> by_hash;
  for (const auto& r : runs) {
    const std::string hash = StringField(r, "config_hash"), profile = StatedProfile(r);
    if (!hash.empty() && !profile.empty()) by_hash.emplace(hash, profile);
  }
  std::vector<std::string> profiles;
  for (const auto& r : runs) {
    std::string profile = StatedProfile(r);
    if (profile.empty()) {
      const auto known = by_hash.find(StringField(r, "config_hash"));
      profile = known != by_hash.end() ? known->second : kDefaultProfile;
    }
    profiles.push_back(profile);
  }
  return profiles;
}

enum class Part { kNone, kPlanning, kTracking };

Part PartOf(const nlohmann::json& record, const CalibrationOptions& o) {
  const std::string planner = StringField(record, "planner");
  const std::string scene = StringField(record, "scene");
  if ((planner == o.reference || planner == o.candidate) && FindPaperPlanningScene(scene)) {
    return Part::kPlanning;
  }
  if ((planner == o.tracking_without || planner == o.tracking_with) &&
      FindPaperTrackingScene(scene)) {
    return Part::kTracking;
  }
  return Part::kNone;
}

std::string Quoted(const std::vector<std::string>& names, const std::string& conjunction) {
  std::string text;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) text += i + 1 == names.size() ? " " + conjunction + " " : ", ";
    text += "\"" + names[i] + "\"";
  }
  return text;
}

std::string SceneList(bool tracking) {
  std::string text;
  auto add = [&](const std::string& scene) { text += (text.empty() ? "" : ", ") + scene; };
  if (tracking) {
    for (const auto& s : PaperTrackingScenes()) add(s.scene);
  } else {
    for (const auto& s : PaperPlanningScenes()) add(s.scene);
  }
  return text;
}

std::string DirectoriesText(const CalibrationOptions& o) {
  std::string text;
  for (const auto& d : o.directories) text += (text.empty() ? "" : ", ") + d;
  return text.empty() ? "the records" : text;
}

void RequireDistinctLabels(const CalibrationOptions& o) {
  std::vector<std::string> labels;
  for (const auto* label : {&o.reference, &o.candidate, &o.tracking_without, &o.tracking_with}) {
    AddOnce(&labels, *label);
  }
  if (labels.size() == 4) return;
  throw InputError(
      "--reference, --candidate, --tracking-without, --tracking-with: the calibration table "
      "needs four different planner labels (a record's label says which part it feeds), got " +
      Quoted({o.reference, o.candidate, o.tracking_without, o.tracking_with}, "and"));
}

[[noreturn]] void ThrowNothingMatches(const std::vector<nlohmann::json>& runs,
                                      const CalibrationOptions& o) {
  std::vector<std::string> planners;
  for (const auto& r : runs) AddOnce(&planners, StringField(r, "planner"));
  throw InputError(
      DirectoriesText(o) + ": no flight record for the calibration table: it reads planners " +
      Quoted({o.reference, o.candidate}, "and") + " (planning sweeps) on " + SceneList(false) +
      ", and " + Quoted({o.tracking_without, o.tracking_with}, "and") + " (latency sweeps) on " +
      SceneList(true) + "; the records have planners " + Quoted(planners, "and") +
      " (name yours with --reference, --candidate, --tracking-without, "
      "--tracking-with)");
}

// The records of one profile that feed the table.
struct ProfileRuns {
  std::vector<nlohmann::json> planning, tracking;
};

void AddPlanningValues(const std::vector<nlohmann::json>& runs, const CalibrationOptions& o,
                       std::map<std::string, SceneValues>* values) {
  if (runs.empty()) return;
  const PlanningTable table = BuildPlanningTable(runs, o.reference, o.metric);
  for (const auto& scene : table.scenes) {
    SceneValues& v = (*values)[scene];
    if (const PlanningCell* baseline = table.Find(scene, o.reference)) {
      v.success_rate = baseline->success_rate;
      v.iterations = baseline->iterations.mean_successful;
      v.trajectory_cost = baseline->cost.mean_successful;
    }
    const PlanningCell* neo = table.Find(scene, o.candidate);
    if (neo != nullptr && neo->has_comparison) {
      v.iteration_change = neo->iterations_vs_reference.completed.relative_change;
      v.replan_time_change = neo->replan_time_vs_reference.completed.relative_change;
    }
  }
}

// The tracking table's means (TrackingJson), so both tables report the same numbers.
void AddTrackingValues(const std::vector<nlohmann::json>& runs, const CalibrationOptions& o,
                       std::map<std::string, SceneValues>* values) {
  if (runs.empty()) return;
  const nlohmann::json tracking = TrackingJson(runs);  // kept: the loop reads into it
  for (const auto& cell : tracking["cells"]) {
    SceneValues& v = (*values)[cell["scene"].get<std::string>()];
    const double position = NumberOrNaN(cell, "tracking_rmse_position_m");
    const double velocity = NumberOrNaN(cell, "tracking_rmse_velocity_mps");
    if (cell["planner"] == o.tracking_without) {
      v.position_rmse_without_m = position;
      v.velocity_rmse_without_mps = velocity;
    } else {
      v.position_rmse_with_m = position;
      v.velocity_rmse_with_mps = velocity;
    }
  }
}

CalibrationValue Judge(double value, const CalibrationBand& band) {
  if (!std::isfinite(value)) return {};
  return {value, band.Contains(value) ? CalibrationVerdict::kInBand : CalibrationVerdict::kOutside};
}

using MeasuredValues = std::map<std::string, std::map<std::string, SceneValues>>;  // profile, scene

// A row per paper scene and quantity the paper has a number for (its tracking scenes are among
// its planning scenes), a value per profile.
void AddCells(const MeasuredValues& measured, CalibrationTable* table) {
  for (const auto& scene : PaperPlanningScenes()) {
    const SceneValues paper = PaperValues(scene.scene);
    for (const auto& q : QuantityDefinitions()) {
      CalibrationCell cell;
      cell.paper = q.value(paper);
      if (!std::isfinite(cell.paper)) continue;
      cell.scene = scene.scene;
      cell.quantity = q.quantity.key;
      cell.band = BandAround(BandNamed(q.quantity.band), cell.paper);
      for (auto& profile : table->profiles) {
        const auto& scenes = measured.at(profile.name);
        const auto it = scenes.find(scene.scene);
        const double value = it == scenes.end() ? kNaN : q.value(it->second);
        const CalibrationValue v = Judge(value, cell.band);
        profile.judged += v.verdict != CalibrationVerdict::kNotAvailable;
        profile.inside += v.verdict == CalibrationVerdict::kInBand;
        cell.values[profile.name] = v;
      }
      table->cells.push_back(cell);
    }
  }
}

CalibrationProfile* ProfileNamed(CalibrationTable* table, const std::string& name) {
  for (auto& p : table->profiles) {
    if (p.name == name) return &p;
  }
  table->profiles.push_back({});
  table->profiles.back().name = name;
  return &table->profiles.back();
}

std::string FormatValue(const QuantityDefinition& q, double value) {
  if (!std::isfinite(value)) return "n/a";
  return q.digits == kPercent ? Percent(value) : Fixed(value, q.digits);
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

void WriteCaption(const CalibrationTable& table, std::ostream& out) {
  const CalibrationOptions& o = table.options;
  out << "Calibration against the paper: its numbers (Tables planning_results and tracking_err) "
         "beside this project's, per scene and flight profile (a record's config.flight.profile, "
         "\""
      << kDefaultProfile << "\" without one). Baseline and NEO are the records labelled "
      << Quoted({o.reference, o.candidate}, "and") << " (planning sweeps), dTf=0 and dTf=1 those "
      << "labelled " << Quoted({o.tracking_without, o.tracking_with}, "and")
      << " (latency sweeps). Success rate over all flights; iterations per replan (the chosen "
         "start's L-BFGS iterations summed over the retry attempts, the planning table's Avg. "
         "Opt. Iterations) and cost ("
      << DescribeMetric(o.metric)
      << ") are means over successful flights. NEO's changes are relative changes of the means "
         "over the flights both planners completed (the planning table's primary paired "
         "comparison); the paper's are its NEO / Baseline - 1 for the scene. RMSE: the mean over "
         "the scene's flights of each flight's RMSE (the tracking table's). Bands, edges "
         "included:";
  for (bool from_issue : {true, false}) {
    if (!from_issue) out << " Chosen here (the issue sets none):";
    for (const auto& b : table.bands) {
      if (b.from_issue == from_issue) out << " " << b.applies_to << ": " << b.rule << ";";
    }
  }
  out << " n/a: no value (no flights for the cell, no successful one, or no pair both "
         "completed), not counted.\n\n";
}

void WriteHeader(const CalibrationTable& table, std::ostream& out) {
  out << "| Scene | Quantity | Paper | Band |";
  for (const auto& p : table.profiles) out << " " << p.name << " | verdict |";
  out << "\n|---|---|---:|---|";
  for (size_t i = 0; i < table.profiles.size(); ++i) out << "---:|---|";
  out << "\n";
}

void WriteRow(const CalibrationTable& table, const CalibrationCell& cell, std::ostream& out) {
  const QuantityDefinition& q = QuantityNamed(cell.quantity);
  out << "| " << cell.scene << " | " << q.quantity.label << " | " << FormatValue(q, cell.paper)
      << " | [" << FormatValue(q, cell.band.low) << ", " << FormatValue(q, cell.band.high) << "] |";
  for (const auto& p : table.profiles) {
    const CalibrationValue& v = cell.values.at(p.name);
    out << " " << FormatValue(q, v.value) << " | " << VerdictName(v.verdict) << " |";
  }
  out << "\n";
}

void WriteCounts(const CalibrationTable& table, std::ostream& out) {
  out << "\n";
  for (const auto& p : table.profiles) {
    out << "- " << p.name << ": " << p.inside << " of " << p.judged << " cells inside their band ("
        << p.planning_flights << " planning flights, " << p.tracking_flights
        << " tracking flights; vehicle "
        << (p.vehicle_models.empty() ? "unknown" : Joined(p.vehicle_models)) << ")\n";
  }
}

}  // namespace

bool CalibrationBand::Contains(double value) const {
  if (!std::isfinite(value)) return false;
  // The paper's decimals are not exact in binary: a success rate exactly 0.15 from the paper's
  // (0.75 against 0.9) must not fall outside by a rounding error.
  const double slack = 1e-9 * std::max({1.0, std::abs(low), std::abs(high)});
  return value >= low - slack && value <= high + slack;
}

const char* VerdictName(CalibrationVerdict verdict) {
  switch (verdict) {
    case CalibrationVerdict::kInBand:
      return "in band";
    case CalibrationVerdict::kOutside:
      return "outside";
    case CalibrationVerdict::kNotAvailable:
      break;
  }
  return "n/a";
}

const CalibrationCell* CalibrationTable::Find(const std::string& scene,
                                              const std::string& quantity) const {
  for (const auto& c : cells) {
    if (c.scene == scene && c.quantity == quantity) return &c;
  }
  return nullptr;
}

const CalibrationProfile* CalibrationTable::FindProfile(const std::string& name) const {
  for (const auto& p : profiles) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

CalibrationTable BuildCalibrationTable(const std::vector<nlohmann::json>& runs,
                                       const CalibrationOptions& options) {
  RequireDistinctLabels(options);
  CostKeyOfMetric(options.metric);  // an unknown metric is an InputError before any work
  CalibrationTable table;
  table.options = options;
  for (const auto& b : BandDefinitions()) table.bands.push_back(b.rule);
  for (const auto& q : QuantityDefinitions()) table.quantities.push_back(q.quantity);
  const std::vector<std::string> profiles = ProfilesOf(runs);
  std::map<std::string, ProfileRuns> groups;
  for (size_t i = 0; i < runs.size(); ++i) {
    const Part part = PartOf(runs[i], options);
    if (part == Part::kNone) continue;
    CalibrationProfile* profile = ProfileNamed(&table, profiles[i]);
    ProfileRuns& group = groups[profiles[i]];
    if (part == Part::kPlanning) {
      group.planning.push_back(runs[i]);
      ++profile->planning_flights;
    } else {
      group.tracking.push_back(runs[i]);
      ++profile->tracking_flights;
    }
    if (const nlohmann::json* config = ConfigOf(runs[i])) {
      AddOnce(&profile->vehicle_models, ConfigString(*config, "vehicle", "model", "ideal"));
    }
  }
  if (table.profiles.empty()) ThrowNothingMatches(runs, options);
  MeasuredValues measured;
  for (const auto& [name, group] : groups) {
    AddPlanningValues(group.planning, options, &measured[name]);
    AddTrackingValues(group.tracking, options, &measured[name]);
  }
  AddCells(measured, &table);
  return table;
}

std::string CalibrationMarkdown(const CalibrationTable& table) {
  std::ostringstream out;
  WriteCaption(table, out);
  WriteHeader(table, out);
  for (const auto& cell : table.cells) WriteRow(table, cell, out);
  WriteCounts(table, out);
  return out.str();
}

nlohmann::json CalibrationJson(const CalibrationTable& table) {
  const CalibrationOptions& o = table.options;
  nlohmann::json profiles = nlohmann::json::array(), flights = nlohmann::json::object(),
                 in_band = nlohmann::json::object();
  for (const auto& p : table.profiles) {
    profiles.push_back(p.name);
    flights[p.name] = {{"planning", p.planning_flights},
                       {"tracking", p.tracking_flights},
                       {"vehicle_models", p.vehicle_models}};
    in_band[p.name] = {{"inside", p.inside}, {"cells", p.judged}};
  }
  nlohmann::json bands = nlohmann::json::object();
  for (const auto& b : table.bands) {
    bands[b.key] = {{"applies_to", b.applies_to}, {"rule", b.rule}, {"from_issue", b.from_issue}};
  }
  nlohmann::json quantities = nlohmann::json::array();
  for (const auto& q : table.quantities) {
    quantities.push_back(
        {{"key", q.key}, {"label", q.label}, {"band", q.band}, {"tracking", q.tracking}});
  }
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& c : table.cells) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [profile, v] : c.values) {
      values[profile] = {{"value", JsonNumber(v.value)}, {"verdict", VerdictName(v.verdict)}};
    }
    cells.push_back({{"scene", c.scene},
                     {"quantity", c.quantity},
                     {"paper", c.paper},
                     {"band", {{"low", JsonNumber(c.band.low)}, {"high", JsonNumber(c.band.high)}}},
                     {"values", values}});
  }
  return {{"schema", "warmstart.report/1"},
          {"table", "calibration"},
          {"labels",
           {{"reference", o.reference},
            {"candidate", o.candidate},
            {"tracking_without", o.tracking_without},
            {"tracking_with", o.tracking_with}}},
          {"metric", o.metric},
          {"metric_description", DescribeMetric(o.metric)},
          {"profiles", profiles},
          {"flights", flights},
          {"bands", bands},
          {"quantities", quantities},
          {"cells", cells},
          {"in_band", in_band}};
}

}  // namespace warmstart::reports
