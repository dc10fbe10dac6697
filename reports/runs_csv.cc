#include "reports/runs_csv.h"

#include <algorithm>
#include <map>
#include <utility>

namespace warmstart::reports {
namespace {

constexpr size_t kMaxExpandedArray = 4;
// A run's identity and outcome first, in this order, when present; the rest as first seen.
const char* const kLeadingColumns[] = {"sweep",    "scene",     "planner", "world_seed",
                                       "run_seed", "run_index", "success"};

using Row = std::vector<std::pair<std::string, std::string>>;

std::string Cell(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

bool IsShortNumericArray(const nlohmann::json& value) {
  if (!value.is_array() || value.empty() || value.size() > kMaxExpandedArray) return false;
  for (const auto& x : value) {
    if (!x.is_number()) return false;
  }
  return true;
}

// Appends the scalar leaves of `value` under `name` (see RunsCsv); `skip` is left out of the top
// level.
void Flatten(const nlohmann::json& value, const std::string& name, const char* skip, Row* row) {
  if (value.is_object()) {
    for (const auto& [key, child] : value.items()) {
      if (name.empty() && skip != nullptr && key == skip) continue;
      Flatten(child, name.empty() ? key : name + "." + key, nullptr, row);
    }
  } else if (value.is_array()) {
    if (!IsShortNumericArray(value)) return;
    for (size_t i = 0; i < value.size(); ++i) {
      row->emplace_back(name + "." + std::to_string(i), Cell(value[i]));
    }
  } else {
    row->emplace_back(name, Cell(value));
  }
}

std::string Quoted(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (const char c : field) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

}  // namespace

std::string RunsCsv(const std::vector<nlohmann::json>& runs) {
  std::vector<Row> rows;
  for (const auto& run : runs) {
    const bool solves = run.value("schema", "") == "warmstart.solves/1";
    Row base;
    Flatten(run, "", solves ? "problems" : nullptr, &base);
    if (!solves) {
      rows.push_back(std::move(base));
      continue;
    }
    for (const auto& problem : run.value("problems", nlohmann::json::array())) {
      Row row = base;
      Flatten(problem, "problem", nullptr, &row);
      rows.push_back(std::move(row));
    }
  }
  std::vector<std::string> columns;
  std::map<std::string, size_t> column_of;
  for (const auto& row : rows) {
    for (const auto& cell : row) {
      if (column_of.emplace(cell.first, columns.size()).second) columns.push_back(cell.first);
    }
  }
  std::vector<std::string> leading;
  for (const char* name : kLeadingColumns) {
    if (column_of.count(name)) leading.push_back(name);
  }
  for (const auto& column : columns) {
    if (std::find(leading.begin(), leading.end(), column) == leading.end()) {
      leading.push_back(column);
    }
  }
  columns = std::move(leading);
  for (size_t c = 0; c < columns.size(); ++c) column_of[columns[c]] = c;
  std::string out;
  for (size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + Quoted(columns[c]);
  out += "\n";
  for (const auto& row : rows) {
    std::vector<std::string> line(columns.size());
    for (const auto& [column, text] : row) line[column_of.at(column)] = text;
    for (size_t c = 0; c < line.size(); ++c) out += (c ? "," : "") + Quoted(line[c]);
    out += "\n";
  }
  return out;
}

}  // namespace warmstart::reports
