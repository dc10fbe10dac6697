#include <iostream>

#include "apps/commands.h"

namespace warmstart::apps {

void AddListCommand(CLI::App* app, AppContext* context, int* exit_code) {
  auto json = std::make_shared<bool>(false);
  auto* cmd = app->add_subcommand("list", "List the registered initializers and their defaults");
  cmd->add_flag("--json", *json, "print JSON for tools");
  cmd->callback([context, json, exit_code] {
    const auto& registry = context->registry;
    if (*json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& name : registry.Names()) {
        const auto& info = registry.Info(name);
        out.push_back({{"name", info.name},
                       {"summary", info.summary},
                       {"available", info.available},
                       {"unavailable_reason", info.unavailable_reason},
                       {"default_config", info.default_config}});
      }
      std::cout << out.dump(2) << "\n";
    } else {
      for (const auto& name : registry.Names()) {
        const auto& info = registry.Info(name);
        std::cout << info.name << (info.available ? "" : " (unavailable: " + info.unavailable_reason + ")")
                  << "\n  " << info.summary << "\n  defaults: " << info.default_config.dump()
                  << "\n";
      }
    }
    *exit_code = 0;
  });
}

}  // namespace warmstart::apps
