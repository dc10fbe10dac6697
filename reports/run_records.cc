#include "reports/run_records.h"

#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "common/error.h"

namespace warmstart::reports {

double NumberOrNaN(const nlohmann::json& record, const char* key) {
  auto it = record.find(key);
  if (it == record.end() || !it->is_number()) return std::numeric_limits<double>::quiet_NaN();
  return it->get<double>();
}

std::vector<nlohmann::json> LoadRuns(const std::vector<std::string>& directories) {
  std::vector<nlohmann::json> runs;
  std::map<std::string, std::string> seen;  // key -> where
  std::string schema;
  for (const auto& directory : directories) {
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
      if (end == std::string::npos) break;  // torn last line
      const std::string line = text.substr(begin, end - begin);
      begin = end + 1;
      if (line.empty()) continue;
      const std::string where = path + ":" + std::to_string(line_number);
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
      const std::string key = record["key"];
      auto [it, inserted] = seen.emplace(key, where);
      if (!inserted) {
        throw InputError(where + ": key: run \"" + key + "\" already recorded at " + it->second);
      }
      runs.push_back(std::move(record));
    }
  }
  return runs;
}

}  // namespace warmstart::reports
