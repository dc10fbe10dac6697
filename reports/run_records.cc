#include "reports/run_records.h"

#include <algorithm>

#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "common/error.h"

namespace warmstart::reports {
namespace {

// Keys every report reads; a record without one of them (an older or renamed field) is an
// error, never a silent 0.
const std::vector<const char*> kIdentityKeys = {"scene", "planner", "failure_reason"};
const std::vector<const char*> kFlightMetricKeys = {"trajectory_cost",
                                                    "trajectory_cost_paper_text",
                                                    "replans",
                                                    "mean_replan_time_ms",
                                                    "median_replan_time_ms",
                                                    "mean_iterations",
                                                    "median_iterations",
                                                    "mean_total_iterations",
                                                    "mean_evaluations",
                                                    "mean_attempts",
                                                    "retried_replans",
                                                    "mean_init_time_ms",
                                                    "mean_opt_time_ms",
                                                    "opt_time_per_iteration_ms",
                                                    "opt_time_per_evaluation_ms",
                                                    "tracking_rmse_position_m",
                                                    "tracking_rmse_velocity_mps",
                                                    "late_splices"};
const std::vector<const char*> kProblemNumberKeys = {
    "index",   "iterations", "total_iterations", "evaluations", "attempts",
    "init_ms", "opt_ms",     "total_ms",         "total_cpu_ms"};

[[noreturn]] void Missing(const std::string& where, const std::string& key,
                          const std::string& expected, const nlohmann::json* got) {
  throw InputError(where + ": " + key + ": " +
                   (got == nullptr ? "required key is missing (expected " + expected + ")"
                                   : "expected " + expected + ", got " + got->dump()));
}

void RequireNumber(const nlohmann::json& object, const std::string& where, const std::string& path,
                   const char* key, bool null_allowed) {
  auto it = object.find(key);
  const std::string expected = null_allowed ? "a number or null" : "a number";
  if (it == object.end()) Missing(where, path + key, expected, nullptr);
  if (!(it->is_number() || (null_allowed && it->is_null()))) {
    Missing(where, path + key, expected, &*it);
  }
}

void RequireOfType(const nlohmann::json& object, const std::string& where, const std::string& path,
                   const char* key, nlohmann::json::value_t type, const char* expected) {
  auto it = object.find(key);
  if (it == object.end()) Missing(where, path + key, expected, nullptr);
  const bool ok = type == nlohmann::json::value_t::number_unsigned
                      ? it->is_number_unsigned() || (it->is_number_integer() && *it >= 0)
                      : it->type() == type;
  if (!ok) Missing(where, path + key, expected, &*it);
}

void ValidateRecord(const nlohmann::json& r, const std::string& schema, const std::string& where) {
  using T = nlohmann::json::value_t;
  RequireOfType(r, where, "", "success", T::boolean, "true or false");
  for (const char* key : kIdentityKeys) RequireOfType(r, where, "", key, T::string, "a string");
  RequireOfType(r, where, "", "world_seed", T::number_unsigned, "an integer >= 0");
  RequireOfType(r, where, "", "run_seed", T::number_unsigned, "an integer >= 0");
  // Records the sweep runner made: the run threw ("error"), its process died ("crashed") or was
  // killed past --run-timeout ("timeout" with wall_timeout_s). Only identity and message.
  const bool runner_made = r["failure_reason"] == "error" || r["failure_reason"] == "crashed" ||
                           (r["failure_reason"] == "timeout" && r.contains("wall_timeout_s"));
  if (runner_made) {
    RequireOfType(r, where, "", "error", T::string, "the error message");
    return;
  }
  if (schema == "warmstart.flight/1") {
    for (const char* key : kFlightMetricKeys) RequireNumber(r, where, "", key, true);
    return;
  }
  RequireOfType(r, where, "", "problems", T::array, "an array of solved problems");
  for (size_t i = 0; i < r["problems"].size(); ++i) {
    const nlohmann::json& p = r["problems"][i];
    const std::string path = "problems[" + std::to_string(i) + "].";
    if (!p.is_object()) Missing(where, path.substr(0, path.size() - 1), "an object", &p);
    for (const char* key : kProblemNumberKeys) RequireNumber(p, where, path, key, false);
    RequireOfType(p, where, path, "fingerprint", T::string, "a string");
    RequireOfType(p, where, path, "ok", T::boolean, "true or false");
    RequireOfType(p, where, path, "accepted", T::boolean, "true or false");
    if (p["ok"].get<bool>()) {
      RequireOfType(p, where, path, "cost", T::object, "the cost terms");
      RequireNumber(p["cost"], where, path + "cost.", "total", true);
    }
  }
}

// The record on the line at `where` (path:line): a JSON object with a known schema, the schema
// of the lines before it (`*schema`, set by the first line), and a run key.
nlohmann::json ParseRecordLine(const std::string& line, const std::string& where,
                               std::string* schema_of_lines) {
  std::string& schema = *schema_of_lines;
  nlohmann::json record;
  try {
    record = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": not a JSON object");
  }
  if (!record.is_object() || !record.contains("schema") || !record["schema"].is_string()) {
    throw InputError(where + ": expected a run record with a \"schema\"");
  }
  const std::string record_schema = record["schema"];
  if (record_schema != "warmstart.flight/1" && record_schema != "warmstart.solves/1") {
    throw InputError(where + ": schema: expected \"warmstart.flight/1\" or "
                     "\"warmstart.solves/1\", got \"" + record_schema + "\"");
  }
  if (schema.empty()) schema = record_schema;
  if (record_schema != schema) {
    throw InputError(where + ": schema: expected \"" + schema +
                     "\" like the lines before it (mixed-schema runs), got \"" +
                     record_schema + "\"");
  }
  if (!record.contains("key") || !record["key"].is_string()) {
    throw InputError(where + ": key: expected the run key string");
  }
  return record;
}

}  // namespace

void AddOnce(std::vector<std::string>* list, const std::string& value) {
  if (std::find(list->begin(), list->end(), value) == list->end()) list->push_back(value);
}

double NumberOrNaN(const nlohmann::json& record, const char* key) {
  auto it = record.find(key);
  if (it == record.end() || !it->is_number()) return std::numeric_limits<double>::quiet_NaN();
  return it->get<double>();
}

std::string TornFinalLineNotice(const std::string& runs_path) {
  return runs_path + ": 1 torn final line ignored (the run will be redone by --resume)";
}

std::vector<nlohmann::json> LoadRuns(const std::vector<std::string>& directories,
                                     std::vector<std::string>* notices,
                                     std::vector<size_t>* directory_of_run) {
  std::vector<nlohmann::json> runs;
  std::map<std::string, std::string> seen;  // key -> where
  std::string schema;
  if (directory_of_run) directory_of_run->clear();
  for (size_t d = 0; d < directories.size(); ++d) {
    const std::string& directory = directories[d];
    const std::string path = directory + "/runs.jsonl";
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open (is " + directory + " a sweep directory?)");
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    size_t begin = 0;
    int line_number = 0;
    while (begin < text.size()) {
      size_t end = text.find('\n', begin);
      ++line_number;
      if (end == std::string::npos) {  // a sweep still running, or killed mid-append
        if (notices) notices->push_back(TornFinalLineNotice(path));
        break;
      }
      const std::string line = text.substr(begin, end - begin);
      begin = end + 1;
      if (line.empty()) continue;
      const std::string where = path + ":" + std::to_string(line_number);
      nlohmann::json record = ParseRecordLine(line, where, &schema);
      const std::string key = record["key"];
      auto [it, inserted] = seen.emplace(key, where);
      if (!inserted) {
        throw InputError(where + ": key: run \"" + key + "\" already recorded at " + it->second);
      }
      ValidateRecord(record, schema, where);
      runs.push_back(std::move(record));
      if (directory_of_run) directory_of_run->push_back(d);
    }
  }
  return runs;
}

void SortBySweepIndex(std::vector<nlohmann::json>* runs) {
  std::stable_sort(runs->begin(), runs->end(), [](const auto& a, const auto& b) {
    return a.value("sweep_index", 0) < b.value("sweep_index", 0);
  });
}

std::string DefaultReferencePlanner(const std::vector<nlohmann::json>& runs) {
  for (const auto& r : runs) {
    if (r.value("initializer", "") == "uniform") return r.value("planner", "");
  }
  return runs.empty() ? "" : runs.front().value("planner", "");
}

MultistartRoles MultistartRolesOf(const std::vector<nlohmann::json>& runs) {
  MultistartRoles roles;
  for (const auto& r : runs) {
    if (r.value("initializer", "") != "multistart") continue;
    const nlohmann::json params = r.value("planner_params", nlohmann::json::object());
    const std::string label = r.value("planner", "");
    const bool one_start = params.contains("offsets_m") && params["offsets_m"].size() == 1;
    if (roles.cost_reference.empty() && !one_start) roles.cost_reference = label;
    if (one_start && std::find(roles.starts.begin(), roles.starts.end(), label) ==
                         roles.starts.end()) {
      roles.starts.push_back(label);
    }
  }
  return roles;
}

}  // namespace warmstart::reports
