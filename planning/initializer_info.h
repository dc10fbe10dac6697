#pragma once

// MakeInitializerInfo: the registry entry of an initializer class and its Serialize-declared config.

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "common/config_archive.h"
#include "common/json_reader.h"
#include "planning/registry.h"

namespace warmstart {


// Builds the registry entry of an initializer `Impl` configured by `Config`, and Impl has a
// constructor taking a Config. Config declares its params with a `Serialize(Archive*)` member
// template (common/config_archive.h). Configs written for the older interface, with
// `void Read(JsonObjectReader*)` (overriding its defaults) and `nlohmann::json ToJson() const`,
// still work.
template <typename Config, typename Impl>
InitializerInfo MakeInitializerInfo(std::string name, std::string summary) {
  InitializerInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  if constexpr (HasSerialize<Config>::value) {
    info.default_config = WriteJson(Config{});
  } else {
    info.default_config = Config{}.ToJson();
  }
  info.factory = [](JsonObjectReader params) -> std::unique_ptr<Initializer> {
    Config config;
    if constexpr (HasSerialize<Config>::value) {
      ApplyJson(std::move(params), &config);
    } else {
      config.Read(&params);
      params.ExpectNoUnknownKeys();
    }
    return std::make_unique<Impl>(config);
  };
  return info;
}

}  // namespace warmstart
