#pragma once

// Sweep records (DIR/runs.jsonl) read strictly into JSON, and the small helpers the report
// tables share over them: sweep order, default planner roles, values by key.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace warmstart::reports {

// Reads DIR/runs.jsonl of every directory (shards of one sweep, or several sweeps) into one
// list. Every line must be a JSON object of one schema (warmstart.flight/1 or
// warmstart.solves/1) with a "key"; a malformed line, a mixed schema or a key seen twice is an
// InputError naming file and line. Records are read strictly: every key a report reads must be
// there with the right type (a number, or null for a value that was not finite), else an
// InputError names the file, the line and the key. A record of a run that threw
// (failure_reason "error") needs only its identity and the error. A torn final line (text
// after the last newline: a sweep still running, or killed mid-append) is skipped, and
// `notices` gets TornFinalLineNotice(path) for it; a torn line elsewhere is a malformed line.
// `directory_of_run`, when given, gets each record's index into `directories`.
std::vector<nlohmann::json> LoadRuns(const std::vector<std::string>& directories,
                                     std::vector<std::string>* notices = nullptr,
                                     std::vector<size_t>* directory_of_run = nullptr);

// "PATH: 1 torn final line ignored (the run will be redone by --resume)".
std::string TornFinalLineNotice(const std::string& runs_path);

// Restores the sweep's order (scenes and planners as configured): parallel jobs record in
// completion order.
void SortBySweepIndex(std::vector<nlohmann::json>* runs);

// The planner the others are compared with by default: the first whose initializer is
// uniform, else the first planner. Empty for no runs.
std::string DefaultReferencePlanner(const std::vector<nlohmann::json>& runs);

// What the multistart planners of a solves sweep are, by default: the cost reference is the
// first with more than one start (the expert); the starts of the cases table are those with
// one offset, in order of appearance.
struct MultistartRoles {
  std::string cost_reference;
  std::vector<std::string> starts;
};
MultistartRoles MultistartRolesOf(const std::vector<nlohmann::json>& runs);

// A numeric field, NaN when absent or not a number.
double NumberOrNaN(const nlohmann::json& record, const char* key);

// Appends `value` to `list` unless it is there already (first-seen order of scenes, planners).
void AddOnce(std::vector<std::string>* list, const std::string& value);

}  // namespace warmstart::reports
