#pragma once

// One way to declare, read, write and override a config (docs/configs.md). A config struct
// declares each field once, in a member template:
//
//   template <class Archive>
//   void Serialize(Archive* a) {
//     a->Visit("resolution_m", &resolution_m, Positive());
//     a->Visit("layout", &layout, kMapLayoutNames);   // an enum, through its name table
//     a->Visit("retry", &retry);                      // a struct with its own Serialize
//     a->Check(max_s > min_s, "max_s", "a number > min_s", max_s);  // across fields
//   }
//
// JsonReadArchive applies a JSON object to the struct through JsonObjectReader (so every error
// names the source, the key path and what was expected, and unknown keys are rejected, listing
// every key the struct visits or asks about with Has(), and the near misses). Keys
// that are absent keep the struct's current values, so the same code reads a whole file, a
// sweep section, a problem's overrides or one `--set`. JsonWriteArchive writes every field
// (a std::optional field only when it is set).
// Checks that need the whole struct stay in the struct's Validate().

#include <array>
#include <climits>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart {

// Field options of Visit.
struct Positive {};     // a finite number > 0 (a vector: every element)
struct NonNegative {};  // a finite number >= 0 (a vector: every element)
struct AtLeast {        // an integer >= min
  int min;
};
struct NonEmpty {};     // an array of at least one element
struct InRange {        // an integer in [min, max]
  int min, max;
};
struct OneOf {  // a string, one of `names` (the error lists them)
  std::vector<std::string> names;
};

struct AnyObject {};  // a JSON object kept as it is (nlohmann::json fields)

class JsonWriteArchive;
// True for a struct with a Serialize(Archive*) member template.
template <typename T, typename = void>
struct HasSerialize : std::false_type {};
template <typename T>
struct HasSerialize<T, std::void_t<decltype(std::declval<T&>().Serialize(
                           static_cast<JsonWriteArchive*>(nullptr)))>> : std::true_type {};
// True for a struct that an array entry may also give as a bare string: a member
// `void ReadShorthand(const std::string&)`.
template <typename T, typename = void>
struct HasShorthand : std::false_type {};
template <typename T>
struct HasShorthand<T, std::void_t<decltype(std::declval<T&>().ReadShorthand(std::string()))>>
    : std::true_type {};
template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

// The names of an enum's values, in the order an error lists them.
template <class E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<E, const char*>> entries) : entries_(entries) {}

  const char* Name(E value) const {
    for (const auto& [v, name] : entries_) {
      if (v == value) return name;
    }
    return "?";
  }
  std::optional<E> Find(std::string_view name) const {
    for (const auto& [v, n] : entries_) {
      if (name == n) return v;
    }
    return std::nullopt;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : entries_) names.push_back(entry.second);
    return names;
  }

 private:
  std::vector<std::pair<E, const char*>> entries_;
};

// Fields of a struct that its JSON keeps in an object of their own: a->Visit("flight", &group)
// with group = FieldGroup(lambda), where the lambda visits the fields.
template <class VisitFields>
struct FieldGroupOf {
  VisitFields visit;
  template <class Archive>
  void Serialize(Archive* a) {
    visit(a);
  }
};
template <class VisitFields>
FieldGroupOf<VisitFields> FieldGroup(VisitFields visit) {
  return {std::move(visit)};
}

class JsonReadArchive {
 public:
  static constexpr bool kReading = true;

  explicit JsonReadArchive(JsonObjectReader* reader) : r_(reader) {}

  void Visit(const char* key, double* v) { *v = r_->Number(key, *v); }
  void Visit(const char* key, double* v, Positive) { *v = r_->PositiveNumber(key, *v); }
  void Visit(const char* key, double* v, NonNegative) { *v = r_->NonNegativeNumber(key, *v); }
  void Visit(const char* key, int* v) { *v = r_->Integer(key, *v); }
  void Visit(const char* key, int* v, AtLeast bound) {
    *v = r_->Integer(key, *v);
    if (*v < bound.min) r_->Fail(key, "an integer >= " + std::to_string(bound.min), *v);
  }
  void Visit(const char* key, int* v, InRange range) {
    *v = r_->Integer(key, *v);
    if (*v < range.min || *v > range.max) {
      r_->Fail(key,
               "an integer in [" + std::to_string(range.min) + ", " + std::to_string(range.max) +
                   "]",
               *v);
    }
  }
  void Visit(const char* key, uint64_t* v) {
    if (!r_->Has(key)) return;
    const nlohmann::json& value = r_->Raw(key);
    if (!value.is_number_unsigned()) r_->Fail(key, "an integer >= 0", value);
    *v = value.get<uint64_t>();
  }
  void Visit(const char* key, bool* v) { *v = r_->Bool(key, *v); }
  void Visit(const char* key, std::string* v, const OneOf& choice) {
    *v = r_->Choice(key, choice.names, *v);
  }
  void Visit(const char* key, std::vector<int>* v, NonEmpty, AtLeast bound) {
    if (!r_->Has(key)) return;
    const nlohmann::json& value = r_->Raw(key);
    const std::string expected = "a non-empty array of integers >= " + std::to_string(bound.min);
    if (!value.is_array() || value.empty()) r_->Fail(key, expected, value);
    std::vector<int> read;
    for (const auto& x : value) {
      if (!x.is_number_integer() || x.get<int64_t>() < bound.min || x.get<int64_t>() > INT_MAX) {
        r_->Fail(key, expected, value);
      }
      read.push_back(x.get<int>());
    }
    *v = std::move(read);
  }
  void Visit(const char* key, std::vector<uint64_t>* v, NonEmpty) {
    if (!r_->Has(key)) return;
    const nlohmann::json& value = r_->Raw(key);
    const char* expected = "a non-empty array of integers >= 0";
    if (!value.is_array() || value.empty()) r_->Fail(key, expected, value);
    std::vector<uint64_t> read;
    for (const auto& x : value) {
      if (!x.is_number_unsigned()) r_->Fail(key, expected, value);
      read.push_back(x.get<uint64_t>());
    }
    *v = std::move(read);
  }
  void Visit(const char* key, nlohmann::json* v, AnyObject) {
    if (r_->Has(key)) *v = r_->Object(key).json();
  }
  // An array of structs: each entry an object (or, for a struct with ReadShorthand, a string),
  // read over a default-constructed T; errors name the entry ("planners[2].label").
  template <class T>
  void Visit(const char* key, std::vector<T>* v, NonEmpty) {
    if (!r_->Has(key)) return;
    const nlohmann::json& value = r_->Raw(key);
    if (!value.is_array() || value.empty()) r_->Fail(key, "a non-empty array", value);
    std::vector<T> read;
    for (size_t i = 0; i < value.size(); ++i) {
      T entry;
      if constexpr (HasShorthand<T>::value) {
        if (value[i].is_string()) {
          entry.ReadShorthand(value[i].template get<std::string>());
          read.push_back(std::move(entry));
          continue;
        }
      }
      JsonObjectReader reader(value[i], r_->source(),
                              r_->KeyPath(key) + "[" + std::to_string(i) + "]");
      JsonReadArchive archive(&reader);
      entry.Serialize(&archive);
      reader.ExpectNoUnknownKeys();
      read.push_back(std::move(entry));
    }
    *v = std::move(read);
  }
  template <size_t N>
  void Visit(const char* key, std::array<double, N>* v) {
    ReadArray(key, v, "numbers", [](double) { return true; });
  }
  template <size_t N>
  void Visit(const char* key, std::array<double, N>* v, Positive) {
    ReadArray(key, v, "numbers > 0", [](double x) { return x > 0; });
  }
  // A pair of numbers, JSON [first, second].
  void Visit(const char* key, std::pair<double, double>* v) {
    if (!r_->Has(key)) return;
    const Eigen::VectorXd read = r_->Vector(key, 2);
    *v = {read[0], read[1]};
  }
  // An optional field: an absent key leaves it as it is (nullopt in a fresh struct), a present
  // one is read as a T, with the same options, over its value (or a default T).
  template <class T, class... Options>
  void Visit(const char* key, std::optional<T>* v, const Options&... options) {
    if (!r_->Has(key)) return;
    T value = v->value_or(T{});
    Visit(key, &value, options...);
    *v = std::move(value);
  }
  void Visit(const char* key, std::string* v) { *v = r_->String(key, *v); }
  void Visit(const char* key, Eigen::Vector3d* v) { *v = r_->Vector3(key, *v); }
  void Visit(const char* key, Eigen::Vector3d* v, Positive) {
    *v = r_->Vector3(key, *v);
    if ((v->array() <= 0).any()) r_->Fail(key, "three numbers > 0", r_->json().at(key));
  }
  void Visit(const char* key, Eigen::Vector3d* v, NonNegative) {
    *v = r_->Vector3(key, *v);
    if ((v->array() < 0).any()) r_->Fail(key, "three numbers >= 0", r_->json().at(key));
  }
  void Visit(const char* key, std::vector<double>* v, NonEmpty) {
    ReadNumbers(key, v, "a non-empty array of numbers", [](double) { return true; });
  }
  void Visit(const char* key, std::vector<double>* v, NonEmpty, Positive) {
    ReadNumbers(key, v, "a non-empty array of numbers > 0", [](double x) { return x > 0; });
  }
  template <class E>
  void Visit(const char* key, E* v, const EnumNames<E>& names) {
    *v = *names.Find(r_->Choice(key, names.Names(), names.Name(*v)));
  }
  // A nested struct: a JSON object with its own keys, applied over the struct's values.
  template <class T>
  void Visit(const char* key, T* nested) {
    static_assert(std::is_class_v<T>, "Visit: a struct with a Serialize member");
    if (!r_->Has(key)) return;
    if constexpr (HasShorthand<T>::value) {
      const nlohmann::json& value = r_->Raw(key);
      if (value.is_string()) {
        nested->ReadShorthand(value.template get<std::string>());
        return;
      }
    }
    JsonObjectReader reader = r_->Object(key);
    JsonReadArchive archive(&reader);
    nested->Serialize(&archive);
    reader.ExpectNoUnknownKeys();
  }

  // Fails naming `key` unless `ok` (a check across fields, or a bound no option expresses).
  template <class Value>
  void Check(bool ok, const char* key, const std::string& expected, const Value& got) {
    if (!ok) r_->Fail(key, expected, got);
  }

  // Fails naming this object (not one key) unless `ok`.
  void CheckObject(bool ok, const std::string& expected) {
    if (ok) return;
    throw InputError(r_->source() + ": " + (r_->path().empty() ? "top level" : r_->path()) +
                     ": expected " + expected);
  }
  // The key must be present (an error naming it otherwise); its Visit follows.
  void Require(const char* key) { r_->Raw(key); }
  // Whether `key` is given; a key asked about is accepted (listed among the known keys), so a
  // key read only under a condition ("solves", "profile", "retry") still counts as known.
  bool Has(const char* key) { return r_->Has(key); }
  JsonObjectReader* reader() { return r_; }

 private:
  template <size_t N, class Accept>
  void ReadArray(const char* key, std::array<double, N>* v, const char* expected, Accept accept) {
    if (!r_->Has(key)) return;
    const Eigen::VectorXd read = r_->Vector(key, static_cast<int>(N));
    for (size_t i = 0; i < N; ++i) {
      if (!accept(read[i])) r_->Fail(key, expected, r_->json().at(key));
      (*v)[i] = read[i];
    }
  }
  template <class Accept>
  void ReadNumbers(const char* key, std::vector<double>* v, const char* expected, Accept accept) {
    if (!r_->Has(key)) return;
    const Eigen::VectorXd read = r_->Vector(key, -1);
    bool ok = read.size() > 0;
    for (Eigen::Index i = 0; i < read.size(); ++i) ok = ok && accept(read[i]);
    if (!ok) r_->Fail(key, expected, r_->json().at(key));
    v->assign(read.data(), read.data() + read.size());
  }

  JsonObjectReader* r_;
};

class JsonWriteArchive {
 public:
  static constexpr bool kReading = false;

  template <class T, class... Options>
  void Visit(const char* key, T* v, const Options&... options) {
    if constexpr (IsOptional<T>::value) {  // written only when set
      if (v->has_value()) Visit(key, &**v, options...);
    } else if constexpr (std::is_enum_v<T>) {
      static_assert(sizeof...(Options) == 1, "Visit: an enum needs its EnumNames");
      json_[key] = std::string((options.Name(*v), ...));
    } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
      json_[key] = warmstart::ToJson(*v);
    } else if constexpr (HasSerialize<T>::value) {
      JsonWriteArchive archive;
      v->Serialize(&archive);
      json_[key] = std::move(archive.json_);
    } else if constexpr (IsVector<T>::value) {
      if constexpr (HasSerialize<typename T::value_type>::value) {
        nlohmann::json entries = nlohmann::json::array();
        for (auto& entry : *v) {
          JsonWriteArchive archive;
          entry.Serialize(&archive);
          entries.push_back(std::move(archive.json_));
        }
        json_[key] = std::move(entries);
      } else {
        json_[key] = *v;
      }
    } else {  // numbers, strings, arrays of them, pairs (as [first, second])
      json_[key] = *v;
    }
  }
  template <class Value>
  void Check(bool, const char*, const std::string&, const Value&) {}
  void Require(const char*) {}
  void CheckObject(bool, const std::string&) {}
  bool Has(const char*) { return true; }

  nlohmann::json& json() { return json_; }

 private:
  nlohmann::json json_ = nlohmann::json::object();
};

// A JSON object read by `reader` (a file, or an object of a bigger file: the reader knows its
// key path) applied over `config`: absent keys keep their values, unknown keys are errors. On an
// error `config` is left as it was.
template <class T>
void ApplyJson(JsonObjectReader reader, T* config) {
  T result = *config;
  JsonReadArchive archive(&reader);
  result.Serialize(&archive);
  reader.ExpectNoUnknownKeys();
  *config = std::move(result);
}

// The same for `patch`, a JSON object from `source` at key path `path` ("" at its top level).
template <class T>
void ApplyJson(const nlohmann::json& patch, const std::string& source, T* config,
               const std::string& path = "") {
  JsonObjectReader reader(patch, source, path);
  ApplyJson(std::move(reader), config);
}

// `patch` applied over `config` (as ApplyJson), then the whole-config checks of its
// `Validate()`, whose InputError is prefixed with `source` (and `path`).
template <class T>
void ApplyJsonAndValidate(const nlohmann::json& patch, const std::string& source, T* config,
                          const std::string& path = "") {
  T result = *config;
  ApplyJson(patch, source, &result, path);
  try {
    result.Validate();
  } catch (const InputError& e) {
    throw InputError(source + ": " + (path.empty() ? "" : path + ": ") + e.what());
  }
  *config = std::move(result);
}

// Every field of `config` as JSON.
template <class T>
nlohmann::json WriteJson(const T& config) {
  T copy = config;  // Serialize is one template for both directions, so it takes a mutable struct
  JsonWriteArchive archive;
  copy.Serialize(&archive);
  return std::move(archive.json());
}

// True when `config` writes as a default-constructed T does.
template <class T>
bool IsDefault(const T& config) {
  return WriteJson(config) == WriteJson(T{});
}

// Visits `key` when reading; when writing, only when `always` or the value is not
// `default_value`. For keys added after configs were recorded: configs (and run keys) that leave
// them at their default stay as they were. `always` is true under a preset or profile, so that a
// key set back to its default beside it reads back as written.
template <class Archive, class T, class... Rule>
void VisitUnlessDefault(Archive* a, bool always, const char* key, T* value,
                        const T& default_value, const Rule&... rule) {
  if (Archive::kReading || always || !(*value == default_value)) a->Visit(key, value, rule...);
}

// One `--set`-style override, `a.b=value`, as the patch {"a": {"b": value}}: the value is JSON
// when it parses as JSON and a string otherwise (`occupied`). The key must have `parts`
// dot-separated names; `form` spells that form in errors ("section.key"), `help` is appended to
// the error for a key of the wrong form. Sets *key to the item's key. InputErrors name `flag`.
nlohmann::json KeyValuePatch(const std::string& item, const std::string& flag, int parts,
                             const std::string& form, const std::string& help, std::string* key);

}  // namespace warmstart
