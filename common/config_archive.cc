#include "common/config_archive.h"

#include "common/error.h"

namespace warmstart {

nlohmann::json KeyValuePatch(const std::string& item, const std::string& flag, int parts,
                             const std::string& form, const std::string& help, std::string* key) {
  const size_t eq = item.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(flag + ": expected " + form + "=value, got \"" + item + "\"");
  }
  *key = item.substr(0, eq);
  std::vector<std::string> names;
  for (size_t begin = 0;;) {
    const size_t dot = key->find('.', begin);
    names.push_back(key->substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  bool well_formed = static_cast<int>(names.size()) == parts;
  for (const auto& name : names) well_formed = well_formed && !name.empty();
  if (!well_formed) {
    throw InputError(flag + ": " + *key + ": expected a key of the form " + form + help);
  }
  const std::string text = item.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;  // a bare word: a string
  }
  for (auto name = names.rbegin(); name != names.rend(); ++name) {
    nlohmann::json wrapped = nlohmann::json::object();
    wrapped[*name] = std::move(value);
    value = std::move(wrapped);
  }
  return value;
}

}  // namespace warmstart
