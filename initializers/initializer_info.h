#pragma once

#include <memory>
#include <string>

#include "common/json_reader.h"
#include "initializers/registry.h"

namespace warmstart {

// Builds the registry entry of an initializer `Impl` configured by `Config`, where Config has
// `void Read(JsonObjectReader*)` (overriding its defaults) and `nlohmann::json ToJson() const`,
// and Impl has a constructor taking a Config.
template <typename Config, typename Impl>
InitializerInfo MakeInitializerInfo(std::string name, std::string summary) {
  InitializerInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.default_config = Config{}.ToJson();
  info.factory = [](const nlohmann::json& params,
                    const std::string& source) -> std::unique_ptr<Initializer> {
    JsonObjectReader reader(params, source);
    Config config;
    config.Read(&reader);
    reader.ExpectNoUnknownKeys();
    return std::make_unique<Impl>(config);
  };
  return info;
}

}  // namespace warmstart
