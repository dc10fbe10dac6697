#include "reports/protocol_check.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.h"

namespace warmstart::reports {
namespace {

constexpr char kNotSet[] = "(not set)";

// Keys of a resolved config that change no result.
const std::set<std::string> kNotRules = {"camera.num_threads"};

// Leaves of `value` under `prefix` (objects flattened with "."; arrays and scalars are leaves).
void Flatten(const nlohmann::json& value, const std::string& prefix,
             std::map<std::string, std::string>* out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, child] : value.items()) {
      Flatten(child, prefix.empty() ? key : prefix + "." + key, out);
    }
    return;
  }
  if (!prefix.empty()) (*out)[prefix] = value.dump();
}

// The sweep.json keys that are rules, or false when the file is not there.
bool ReadSweepFileRules(const std::string& directory, std::map<std::string, std::string>* rules) {
  const std::string path = directory + "/sweep.json";
  std::ifstream in(path);
  if (!in) return false;
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": not JSON (the sweep's resolved config, written by `sweep`)");
  }
  if (!file.is_object() || !file.contains("config") || !file["config"].is_object()) {
    throw InputError(path + ": config: expected the sweep's resolved config object");
  }
  const nlohmann::json& config = file["config"];
  for (const char* key : {"experiment", "world_generator"}) {
    (*rules)[key] = config.contains(key) ? config[key].dump() : kNotSet;
  }
  if (config.value("experiment", "") != "solves") return true;
  for (const char* section : {"flight", "optimizer", "map"}) {
    if (config.contains(section)) Flatten(config[section], section, rules);
  }
  if (config.contains("solves") && config["solves"].is_object()) {
    nlohmann::json solves = config["solves"];
    if (solves.contains("source_planner") && solves["source_planner"].is_object()) {
      solves["source_planner"].erase("label");  // a name, not a rule
    }
    Flatten(solves, "solves", rules);
  }
  return true;
}

}  // namespace

DirectoryRules RulesOfDirectory(const std::string& directory,
                                const std::vector<const nlohmann::json*>& runs) {
  DirectoryRules result;
  result.directory = directory;
  result.has_sweep_file = ReadSweepFileRules(directory, &result.rules);
  // Each config key's values over the directory's flight records, absence included.
  std::vector<std::map<std::string, std::string>> configs;
  std::set<std::string> keys;
  for (const nlohmann::json* run : runs) {
    const std::string planner = run->value("planner", "");
    if (std::find(result.planners.begin(), result.planners.end(), planner) ==
        result.planners.end()) {
      result.planners.push_back(planner);
    }
    if (!run->contains("config") || !(*run)["config"].is_object()) continue;
    std::map<std::string, std::string> flat;
    Flatten((*run)["config"], "", &flat);
    for (const auto& entry : flat) keys.insert(entry.first);
    configs.push_back(std::move(flat));
  }
  result.has_flight_configs = !configs.empty();
  for (const std::string& key : keys) {
    if (kNotRules.count(key) != 0) continue;
    std::set<std::string> values;
    for (const auto& config : configs) {
      auto it = config.find(key);
      values.insert(it == config.end() ? kNotSet : it->second);
    }
    if (values.size() == 1) {
      result.rules["config." + key] = *values.begin();
    } else {
      result.planners_own.insert("config." + key);
    }
  }
  return result;
}

std::vector<RuleDifference> DifferingRules(const std::vector<DirectoryRules>& directories) {
  std::set<std::string> keys;
  for (const auto& d : directories) {
    for (const auto& entry : d.rules) keys.insert(entry.first);
  }
  std::vector<RuleDifference> differences;
  for (const std::string& key : keys) {
    const bool from_records = key.rfind("config.", 0) == 0;
    RuleDifference difference{key, {}};
    std::set<std::string> values;
    for (const auto& d : directories) {
      const bool has_source = from_records ? d.has_flight_configs : d.has_sweep_file;
      if (!has_source) continue;
      auto it = d.rules.find(key);
      if (it == d.rules.end()) {
        if (d.planners_own.count(key) != 0) continue;  // the planners' own here
        difference.values.emplace_back(d.directory, kNotSet);
      } else {
        difference.values.emplace_back(d.directory, it->second);
      }
      values.insert(difference.values.back().second);
    }
    if (values.size() > 1) differences.push_back(std::move(difference));
  }
  return differences;
}

std::string MixedRulesMessage(const std::vector<RuleDifference>& differences) {
  std::ostringstream out;
  out << "the merged directories were run under different rules, so their records are not "
         "comparable:";
  constexpr size_t kShownWithValues = 12;
  for (size_t i = 0; i < differences.size() && i < kShownWithValues; ++i) {
    out << "\n  " << differences[i].key << ":";
    for (const auto& [directory, value] : differences[i].values) {
      out << " " << value << " in " << directory << ";";
    }
  }
  if (differences.size() > kShownWithValues) {
    out << "\n  and " << differences.size() - kShownWithValues << " more keys:";
    for (size_t i = kShownWithValues; i < differences.size(); ++i) {
      out << (i == kShownWithValues ? " " : ", ") << differences[i].key;
    }
  }
  out << "\nfly them again under one config, or pass --allow-mixed to compare them anyway (the "
         "report then lists these keys per planner)";
  return out.str();
}

namespace {

// Per planner: its directories and the differing keys' values there.
std::vector<std::pair<std::string, std::vector<std::string>>> DirectoriesOfPlanners(
    const std::vector<DirectoryRules>& directories) {
  std::vector<std::pair<std::string, std::vector<std::string>>> planners;
  for (const auto& d : directories) {
    for (const auto& planner : d.planners) {
      auto it = std::find_if(planners.begin(), planners.end(),
                             [&](const auto& p) { return p.first == planner; });
      if (it == planners.end()) it = planners.insert(planners.end(), {planner, {}});
      it->second.push_back(d.directory);
    }
  }
  return planners;
}

std::string ValueIn(const RuleDifference& difference, const std::string& directory) {
  for (const auto& [d, value] : difference.values) {
    if (d == directory) return value;
  }
  return "(not compared)";
}

}  // namespace

std::string MixedRulesCaption(const std::vector<DirectoryRules>& directories,
                              const std::vector<RuleDifference>& differences) {
  std::ostringstream out;
  out << "**Mixed rules (--allow-mixed):** these records were run under different rules; the "
         "comparisons below pair them anyway.\n";
  for (const auto& [planner, dirs] : DirectoriesOfPlanners(directories)) {
    out << "- " << planner << ":";
    for (const auto& directory : dirs) {
      out << " " << directory << " (";
      for (size_t i = 0; i < differences.size(); ++i) {
        out << (i ? ", " : "") << differences[i].key << " = " << ValueIn(differences[i], directory);
      }
      out << ")";
    }
    out << "\n";
  }
  return out.str() + "\n";
}

nlohmann::json MixedRulesJson(const std::vector<DirectoryRules>& directories,
                              const std::vector<RuleDifference>& differences) {
  nlohmann::json planners = nlohmann::json::array();
  for (const auto& [planner, dirs] : DirectoriesOfPlanners(directories)) {
    nlohmann::json entry = {{"planner", planner}, {"directories", nlohmann::json::array()}};
    for (const auto& directory : dirs) {
      nlohmann::json values = nlohmann::json::object();
      for (const auto& d : differences) values[d.key] = ValueIn(d, directory);
      entry["directories"].push_back({{"directory", directory}, {"rules", values}});
    }
    planners.push_back(entry);
  }
  nlohmann::json keys = nlohmann::json::array();
  for (const auto& d : differences) keys.push_back(d.key);
  return {{"differing_keys", keys}, {"planners", planners}};
}

}  // namespace warmstart::reports
