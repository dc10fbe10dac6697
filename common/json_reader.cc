#include "common/json_reader.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace warmstart {
namespace {

std::string Describe(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

bool IsFiniteNumber(const nlohmann::json& value) {
  return value.is_number() && std::isfinite(value.get<double>());
}

}  // namespace

JsonObjectReader::JsonObjectReader(const nlohmann::json& value, std::string source,
                                   std::string path)
    : value_(value), source_(std::move(source)), path_(std::move(path)) {
  if (!value_.is_object()) {
    throw InputError(source_ + ": " + (path_.empty() ? std::string("top level") : path_) +
                     ": expected an object, got " + Describe(value_));
  }
}

std::string JsonObjectReader::KeyPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void JsonObjectReader::Fail(const std::string& key, const std::string& expected,
                            const nlohmann::json& got) const {
  throw InputError(source_ + ": " + KeyPath(key) + ": expected " + expected + ", got " +
                   Describe(got));
}

bool JsonObjectReader::Has(const std::string& key) {
  known_keys_.insert(key);
  return value_.contains(key);
}

const nlohmann::json& JsonObjectReader::Required(const std::string& key) {
  known_keys_.insert(key);
  auto it = value_.find(key);
  if (it == value_.end()) {
    throw InputError(source_ + ": " + KeyPath(key) + ": required key is missing");
  }
  return *it;
}

double JsonObjectReader::Number(const std::string& key) {
  const auto& v = Required(key);
  if (!IsFiniteNumber(v)) Fail(key, "a finite number", v);
  return v.get<double>();
}

double JsonObjectReader::Number(const std::string& key, double default_value) {
  known_keys_.insert(key);
  return Has(key) ? Number(key) : default_value;
}

double JsonObjectReader::PositiveNumber(const std::string& key) {
  double x = Number(key);
  if (!(x > 0)) Fail(key, "a number > 0", value_.at(key));
  return x;
}

double JsonObjectReader::PositiveNumber(const std::string& key, double default_value) {
  known_keys_.insert(key);
  return Has(key) ? PositiveNumber(key) : default_value;
}

double JsonObjectReader::NonNegativeNumber(const std::string& key, double default_value) {
  known_keys_.insert(key);
  if (!Has(key)) return default_value;
  double x = Number(key);
  if (!(x >= 0)) Fail(key, "a number >= 0", value_.at(key));
  return x;
}

int JsonObjectReader::Integer(const std::string& key) {
  const auto& v = Required(key);
  if (!v.is_number_integer()) Fail(key, "an integer", v);
  // get<int>() would silently wrap a larger value (4294967299 -> 3).
  const bool in_range = v.is_number_unsigned()
                            ? v.get<uint64_t>() <= static_cast<uint64_t>(INT_MAX)
                            : v.get<int64_t>() >= INT_MIN && v.get<int64_t>() <= INT_MAX;
  if (!in_range) Fail(key, "an integer in [-2147483648, 2147483647]", v);
  return v.get<int>();
}

int JsonObjectReader::Integer(const std::string& key, int default_value) {
  known_keys_.insert(key);
  return Has(key) ? Integer(key) : default_value;
}

bool JsonObjectReader::Bool(const std::string& key, bool default_value) {
  known_keys_.insert(key);
  if (!Has(key)) return default_value;
  const auto& v = value_.at(key);
  if (!v.is_boolean()) Fail(key, "true or false", v);
  return v.get<bool>();
}

std::string JsonObjectReader::String(const std::string& key) {
  const auto& v = Required(key);
  if (!v.is_string()) Fail(key, "a string", v);
  return v.get<std::string>();
}

std::string JsonObjectReader::String(const std::string& key, const std::string& default_value) {
  known_keys_.insert(key);
  return Has(key) ? String(key) : default_value;
}

std::string JsonObjectReader::Choice(const std::string& key,
                                     const std::vector<std::string>& allowed,
                                     const std::string& default_value) {
  std::string value = String(key, default_value);
  for (const auto& a : allowed) {
    if (a == value) return value;
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  Fail(key, "one of " + list, value);
}

Eigen::VectorXd JsonObjectReader::Vector(const std::string& key, int size) {
  const auto& v = Required(key);
  std::string expected = size < 0 ? std::string("an array of finite numbers")
                                  : "an array of " + std::to_string(size) + " finite numbers";
  if (!v.is_array() || (size >= 0 && static_cast<int>(v.size()) != size)) Fail(key, expected, v);
  Eigen::VectorXd out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (!IsFiniteNumber(v[i])) Fail(key, expected, v);
    out(i) = v[i].get<double>();
  }
  return out;
}

Eigen::Vector3d JsonObjectReader::Vector3(const std::string& key) { return Vector(key, 3); }

Eigen::Vector3d JsonObjectReader::Vector3(const std::string& key,
                                          const Eigen::Vector3d& default_value) {
  known_keys_.insert(key);
  return Has(key) ? Vector3(key) : default_value;
}

Eigen::MatrixXd JsonObjectReader::Columns(const std::string& key, int rows) {
  const auto& v = Required(key);
  std::string expected = "an array of [" + std::to_string(rows) + " finite numbers] arrays";
  if (!v.is_array()) Fail(key, expected, v);
  Eigen::MatrixXd out(rows, v.size());
  for (size_t c = 0; c < v.size(); ++c) {
    const auto& col = v[c];
    if (!col.is_array() || static_cast<int>(col.size()) != rows) Fail(key, expected, v);
    for (int r = 0; r < rows; ++r) {
      if (!IsFiniteNumber(col[r])) Fail(key, expected, v);
      out(r, c) = col[r].get<double>();
    }
  }
  return out;
}

const nlohmann::json& JsonObjectReader::Raw(const std::string& key) { return Required(key); }

JsonObjectReader JsonObjectReader::Object(const std::string& key) {
  const auto& v = Required(key);
  if (!v.is_object()) Fail(key, "an object", v);
  return JsonObjectReader(v, source_, KeyPath(key));
}

std::vector<JsonObjectReader> JsonObjectReader::ObjectArray(const std::string& key) {
  const auto& v = Required(key);
  if (!v.is_array()) Fail(key, "an array of objects", v);
  std::vector<JsonObjectReader> out;
  for (size_t i = 0; i < v.size(); ++i) {
    std::string item = KeyPath(key) + "[" + std::to_string(i) + "]";
    out.emplace_back(v[i], source_, item);
  }
  return out;
}

void JsonObjectReader::ExpectSchema(const std::string& expected) {
  const auto& v = Required("schema");
  if (!v.is_string() || v.get<std::string>() != expected) Fail("schema", "\"" + expected + "\"", v);
}

void JsonObjectReader::ExpectNoUnknownKeys() const {
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    if (!known_keys_.count(it.key())) {
      const std::vector<std::string> known(known_keys_.begin(), known_keys_.end());
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(source_ + ": " + KeyPath(it.key()) + ": unknown key" +
                       DidYouMean(it.key(), known) + " (known keys: " + list + ")");
    }
  }
}

namespace {

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of two
// adjacent characters, each 1.
int EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<int>> d(a.size() + 1, std::vector<int>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::vector<std::string> NearMisses(const std::string& word,
                                    const std::vector<std::string>& candidates) {
  constexpr int kMaxDistance = 2;
  std::vector<std::pair<int, std::string>> scored;
  for (const auto& candidate : candidates) {
    const int distance = EditDistance(word, candidate);
    if (distance > 0 && distance <= kMaxDistance) scored.emplace_back(distance, candidate);
  }
  std::sort(scored.begin(), scored.end());
  scored.erase(std::unique(scored.begin(), scored.end()), scored.end());
  std::vector<std::string> near;
  for (auto& entry : scored) near.push_back(std::move(entry.second));
  return near;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  std::vector<std::string> near = NearMisses(word, candidates);
  if (near.empty()) return "";
  if (near.size() > 3) near.resize(3);  // the closest few
  std::string text = ", did you mean ";
  for (size_t i = 0; i < near.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == near.size() ? " or " : ", ") + ("\"" + near[i] + "\"");
  }
  return text + "?";
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return nlohmann::json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

void WriteJsonFile(const std::string& path, const nlohmann::json& value) {
  // Written beside the target and renamed over it: a full disk or a crash never leaves a
  // truncated file where a good one was.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    std::ofstream out(path);  // a device or pipe (/dev/stdout): written in place
    out << value.dump(2) << "\n";
    out.close();
    if (!out) throw InputError(path + ": write failed");
    return;
  }
  const std::string temporary = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream out(temporary);
    if (!out) {
      throw InputError(path + ": cannot write file (" + std::strerror(errno) + ")");
    }
    out << value.dump(2) << "\n";
    out.close();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::remove(temporary.c_str());
      throw InputError(path + ": write failed (" + why + ")");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temporary.c_str());
    throw InputError(path + ": cannot write file (" + why + ")");
  }
}

nlohmann::json ToJson(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

nlohmann::json ToJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json ColumnsToJson(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (int c = 0; c < m.cols(); ++c) out.push_back(ToJson(Eigen::VectorXd(m.col(c))));
  return out;
}

}  // namespace warmstart
