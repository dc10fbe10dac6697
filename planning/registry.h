#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "planning/initializer.h"

namespace warmstart {

// One registered initializer. `factory` receives the user's params (an object, possibly empty)
// and must reject unknown keys (JsonObjectReader::ExpectNoUnknownKeys) with an InputError that
// names `source`.
struct InitializerInfo {
  std::string name;
  std::string summary;                  // one line
  nlohmann::json default_config;        // every config key with its default
  bool available = true;                // false when a dependency was not built
  // false: the planner returns the first candidate as the trajectory without optimizing it
  // (e.g. `neural-raw`, the NN-only planner). Every Planner construction site honours it.
  bool optimize_candidates = true;
  std::string unavailable_reason;
  std::function<std::unique_ptr<Initializer>(const nlohmann::json& params,
                                             const std::string& source)>
      factory;
};

// The set of initializers a program knows; built in main(), no global state.
class InitializerRegistry {
 public:
  void Add(InitializerInfo info);  // throws std::invalid_argument on a duplicate name
  // Throws InputError for an unknown name (listing the known ones), an unavailable initializer
  // (with the reason), or bad params. `source` names where the params came from.
  std::unique_ptr<Initializer> Make(std::string_view name, const nlohmann::json& params = {},
                                    const std::string& source = "params") const;
  const InitializerInfo& Info(std::string_view name) const;
  bool Contains(std::string_view name) const;
  std::vector<std::string> Names() const;  // sorted

 private:
  std::vector<InitializerInfo> infos_;
};

// Out-of-tree plugins: dlopens `path` and calls its
//   extern "C" void warmstart_register_initializers(warmstart::InitializerRegistry*);
// Throws InputError naming the library when it cannot be loaded or lacks the symbol.
void LoadInitializerPlugin(const std::string& path, InitializerRegistry* registry);

}  // namespace warmstart

// The entry point a plugin library defines.
extern "C" void warmstart_register_initializers(warmstart::InitializerRegistry* registry);
