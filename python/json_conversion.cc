// JSON <-> Python objects (python/bindings.h).
#include <cmath>
#include <string>

#include "common/error.h"
#include "python/bindings.h"

namespace warmstart::python {

py::object JsonToPython(const nlohmann::json& json) {
  switch (json.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(json.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(json.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(json.get<uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(json.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(json.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : json) list.append(JsonToPython(item));
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : json.items()) dict[py::str(key)] = JsonToPython(value);
      return std::move(dict);
    }
    default:
      return py::none();
  }
}

nlohmann::json PythonToJson(const py::handle& object, const std::string& source) {
  if (object.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(object)) return object.cast<bool>();
  if (py::isinstance<py::int_>(object)) {
    // As a JSON file is parsed: a non-negative integer is unsigned.
    const int64_t value = object.cast<int64_t>();
    return value >= 0 ? nlohmann::json(static_cast<uint64_t>(value)) : nlohmann::json(value);
  }
  if (py::isinstance<py::float_>(object)) return object.cast<double>();
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::isinstance<py::dict>(object)) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : object.cast<py::dict>()) {
      const std::string name = py::str(key);
      out[name] = PythonToJson(value, source + "." + name);
    }
    return out;
  }
  // numpy scalars and arrays, tuples and lists.
  if (py::hasattr(object, "tolist") && !py::isinstance<py::list>(object)) {
    return PythonToJson(object.attr("tolist")(), source);
  }
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    nlohmann::json out = nlohmann::json::array();
    int i = 0;
    for (const auto& item : object) {
      out.push_back(PythonToJson(item, source + "[" + std::to_string(i++) + "]"));
    }
    return out;
  }
  throw InputError(source + ": expected a JSON value (dict, list, str, number, bool or None), got " +
                   std::string(py::str(py::type::of(object).attr("__name__"))));
}

}  // namespace warmstart::python
