#pragma once

// The initializer registry: what each entry knows (name, summary, defaults, factory) and the set a
// program builds in main(), plugins included.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/json_reader.h"
#include "planning/initializer.h"

namespace warmstart {

// One registered initializer. `factory` receives the user's params (an object, possibly empty)
// in a reader that knows where they came from (the file or flag, and their key path in it, as
// "planners[1].params"), and must reject unknown keys (ExpectNoUnknownKeys), so that every error
// names that source and path.
struct InitializerInfo {
  std::string name;
  std::string summary;                  // one line
  nlohmann::json default_config;        // every config key with its default
  bool available = true;                // false when a dependency was not built
  // false: the planner returns the first candidate as the trajectory without optimizing it
  // (e.g. `neural-raw`, the NN-only planner). Every Planner construction site honours it.
  bool optimize_candidates = true;
  std::string unavailable_reason;
  // What this initializer's time (the records' init and replanning times) includes besides its
  // own work, for its flight records' "init_time_includes" (e.g. a Python initializer's call
  // into the interpreter); empty for C++ initializers, whose records do not have the key.
  std::string time_includes;
  std::function<std::unique_ptr<Initializer>(JsonObjectReader params)> factory;
};

// The set of initializers a program knows; built in main(), no global state.
class InitializerRegistry {
 public:
  void Add(InitializerInfo info);  // throws std::invalid_argument on a duplicate name
  // Throws InputError for an unknown name (UnknownName), an unavailable initializer (with the
  // reason), or bad params. `source` names where the params came from (a file or flag) and
  // `params_path` their key path in it ("planners[1].params"; "" at its top level, as --params).
  std::unique_ptr<Initializer> Make(std::string_view name, const nlohmann::json& params = {},
                                    const std::string& source = "params",
                                    const std::string& params_path = "") const;
  // Throws InputError(UnknownName(name)) for a name not registered.
  const InitializerInfo& Info(std::string_view name) const;
  // The error for an unregistered `name`: the known names, the near misses, and the hint that a
  // plugin may provide it.
  std::string UnknownName(std::string_view name) const;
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
