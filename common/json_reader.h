#pragma once

// Strict reading of JSON objects: every error names the source, the key path and what was
// expected, and unknown keys are rejected (the base of common/config_archive.h).

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/error.h"

namespace warmstart {

// Strict reader of one JSON object. Every accessor, and Has(), marks its key as known (a key the
// reader asks about is a key it accepts, present or not); ExpectNoUnknownKeys() then rejects any
// key nobody asked for, listing every known key and the near misses. Every error is an
// InputError of the form "<source>: <key path>: expected <what>, got <value>".
class JsonObjectReader {
 public:
  // `source` names the file (or flag) the JSON came from; `path` is this object's key path.
  JsonObjectReader(const nlohmann::json& value, std::string source, std::string path = "");

  bool Has(const std::string& key);  // marks `key` as known

  double Number(const std::string& key);  // required finite number
  double Number(const std::string& key, double default_value);
  double PositiveNumber(const std::string& key);  // required, > 0
  double PositiveNumber(const std::string& key, double default_value);
  double NonNegativeNumber(const std::string& key, double default_value);
  int Integer(const std::string& key);
  int Integer(const std::string& key, int default_value);
  bool Bool(const std::string& key, bool default_value);
  std::string String(const std::string& key);
  std::string String(const std::string& key, const std::string& default_value);
  // One of `allowed`; the error lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& default_value);
  // Array of finite numbers; `size` < 0 accepts any length.
  Eigen::VectorXd Vector(const std::string& key, int size);
  Eigen::Vector3d Vector3(const std::string& key);
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& default_value);
  // An array of points, each an array of `rows` numbers: [[x0, y0], [x1, y1], ...] becomes a
  // rows x count matrix with one column per point.
  Eigen::MatrixXd Columns(const std::string& key, int rows);

  const nlohmann::json& Raw(const std::string& key);  // required, any type
  JsonObjectReader Object(const std::string& key);
  std::vector<JsonObjectReader> ObjectArray(const std::string& key);

  // Requires "schema": expected.
  void ExpectSchema(const std::string& expected);
  void ExpectNoUnknownKeys() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& expected,
                         const nlohmann::json& got) const;
  std::string KeyPath(const std::string& key) const;
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }  // this object's key path ("" at the top)
  const nlohmann::json& json() const { return value_; }

 private:
  const nlohmann::json& Required(const std::string& key);

  const nlohmann::json& value_;
  std::string source_;
  std::string path_;
  std::set<std::string> known_keys_;
};

// The entries of `candidates` within Damerau-Levenshtein distance 2 of `word` (an adjacent swap
// counts 1), closest first, ties by name; `word` itself is never one.
std::vector<std::string> NearMisses(const std::string& word,
                                    const std::vector<std::string>& candidates);
// ", did you mean \"a\"?" (or \"a\" or \"b\", at most three) for the near misses of `word`;
// "" when there are none.
std::string DidYouMean(const std::string& word, const std::vector<std::string>& candidates);

// Parses a JSON file; a missing file or a syntax error is an InputError naming the file.
nlohmann::json ReadJsonFile(const std::string& path);
// Writes `value` (pretty-printed) to `path`; throws InputError when the file cannot be written.
void WriteJsonFile(const std::string& path, const nlohmann::json& value);

nlohmann::json ToJson(const Eigen::VectorXd& v);
nlohmann::json ToJson(const Eigen::Vector3d& v);
// One array per column.
nlohmann::json ColumnsToJson(const Eigen::MatrixXd& m);

}  // namespace warmstart
