#include "planning/registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <stdexcept>

#include "common/config_archive.h"
#include "common/error.h"

namespace warmstart {

const char* ToString(InitStatus status) {
  static const EnumNames<InitStatus> names = {
      {InitStatus::kOk, "ok"},
      {InitStatus::kNoPath, "no_path"},
      {InitStatus::kTimeout, "timeout"},
      {InitStatus::kFailed, "failed"}};
  return names.Name(status);
}

void InitializerRegistry::Add(InitializerInfo info) {
  if (Contains(info.name)) {
    throw std::invalid_argument("initializer \"" + info.name + "\" is already registered");
  }
  if (!info.factory) throw std::invalid_argument("initializer \"" + info.name + "\" has no factory");
  infos_.push_back(std::move(info));
}

bool InitializerRegistry::Contains(std::string_view name) const {
  return std::any_of(infos_.begin(), infos_.end(),
                     [&](const InitializerInfo& i) { return i.name == name; });
}

const InitializerInfo& InitializerRegistry::Info(std::string_view name) const {
  for (const auto& info : infos_) {
    if (info.name == name) return info;
  }
  throw InputError(UnknownName(name));
}

std::string InitializerRegistry::UnknownName(std::string_view name) const {
  std::string known;
  for (const auto& n : Names()) known += (known.empty() ? "" : ", ") + n;
  return "unknown initializer \"" + std::string(name) + "\"" +
         DidYouMean(std::string(name), Names()) + " (known: " + known +
         "); is it from a plugin? pass --plugin LIB";
}

std::unique_ptr<Initializer> InitializerRegistry::Make(std::string_view name,
                                                       const nlohmann::json& params,
                                                       const std::string& source,
                                                       const std::string& params_path) const {
  const InitializerInfo& info = Info(name);
  if (!info.available) {
    throw InputError("initializer \"" + info.name + "\" is not available: " +
                     info.unavailable_reason);
  }
  const nlohmann::json object = params.is_null() ? nlohmann::json::object() : params;
  return info.factory(JsonObjectReader(object, source, params_path));
}

std::vector<std::string> InitializerRegistry::Names() const {
  std::vector<std::string> names;
  for (const auto& info : infos_) names.push_back(info.name);
  std::sort(names.begin(), names.end());
  return names;
}

void LoadInitializerPlugin(const std::string& path, InitializerRegistry* registry) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(path + ": cannot load plugin: " + dlerror());
  using RegisterFn = void (*)(InitializerRegistry*);
  auto fn = reinterpret_cast<RegisterFn>(dlsym(handle, "warmstart_register_initializers"));
  if (!fn) {
    dlclose(handle);
    throw InputError(path + ": not a warmstart plugin: it does not define "
                     "extern \"C\" void warmstart_register_initializers("
                     "warmstart::InitializerRegistry*)");
  }
  fn(registry);  // the library stays loaded: its initializers live in it
}

}  // namespace warmstart
