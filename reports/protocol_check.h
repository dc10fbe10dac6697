#pragma once

// The rules runs were flown or solved under, and where merged sweep directories differ in them.
// `report DIR DIR ...` and `scripts/load_runs.py` refuse to compare records whose rules differ
// (two sweeps flown with different retry settings, say) unless told --allow-mixed; then the
// caption lists the differing keys per planner.

#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace warmstart::reports {

// One directory's rules, dotted key -> the value as JSON text ("(not set)" when a record's
// config leaves the key out). What counts as a rule:
//  - from DIR/sweep.json (when it is there): the experiment, the world generator version and,
//    for solves sweeps, the flight, optimizer and map sections as written and the solves section
//    (source planner's initializer, params and overrides; problems per flight; timing);
//  - from the flight records: every key of their resolved `config` (flight, vehicle, controller,
//    camera, map, optimizer, profile, preset), except camera.num_threads (it changes no result).
// A record key whose value differs between the directory's own planners is the planners' own (a
// planner's overrides) and is left out. The scenes, seeds, runs and planners are the design, not
// rules.
struct DirectoryRules {
  std::string directory;
  bool has_sweep_file = false;    // the sweep.json keys were read
  bool has_flight_configs = false;  // the records' config keys were read
  std::map<std::string, std::string> rules;
  std::set<std::string> planners_own;  // record keys whose value differs between its planners
  std::vector<std::string> planners;   // first-seen order
};

// `runs`: this directory's records (LoadRuns of it alone, or the slice of a merged load).
DirectoryRules RulesOfDirectory(const std::string& directory,
                                const std::vector<const nlohmann::json*>& runs);

// A key in which two or more directories differ: each directory's value.
struct RuleDifference {
  std::string key;
  std::vector<std::pair<std::string, std::string>> values;  // (directory, value)
};

// The keys in which the directories differ, sorted. A directory takes part in a key only when
// it has that key's source (a directory without sweep.json is not compared on its keys).
std::vector<RuleDifference> DifferingRules(const std::vector<DirectoryRules>& directories);

// The refusal: "report: the merged directories were run under different rules: ..." naming
// each key with its value per directory, then how to compare them anyway.
std::string MixedRulesMessage(const std::vector<RuleDifference>& differences);

// The caption of a report that compares them anyway (--allow-mixed): one line per planner with
// its directories' values of the differing keys.
std::string MixedRulesCaption(const std::vector<DirectoryRules>& directories,
                              const std::vector<RuleDifference>& differences);
nlohmann::json MixedRulesJson(const std::vector<DirectoryRules>& directories,
                              const std::vector<RuleDifference>& differences);

}  // namespace warmstart::reports
