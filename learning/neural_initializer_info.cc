// The registry entries of the network's initializers. Making one opens the network library
// (learning/torch_library.h); listing them, reading their params and writing their defaults
// does not. Built without libtorch, the entries exist (so names, configs and sweeps stay
// stable) but are marked unavailable.
#include <memory>

#include "common/config_archive.h"
#include "learning/neural_initializer.h"
#include "learning/torch_library.h"

namespace warmstart {
namespace {

InitializerInfo NeuralInfo(std::string name, std::string summary, bool optimize) {
  InitializerInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.default_config = WriteJson(NeuralConfig{});
  info.optimize_candidates = optimize;
#ifndef WARMSTART_WITH_TORCH
  info.available = false;
  info.unavailable_reason = "warmstart was built without libtorch";
#endif
  info.factory = [](JsonObjectReader params) -> std::unique_ptr<Initializer> {
    NeuralConfig config;
    ApplyJson(std::move(params), &config);
    return std::unique_ptr<Initializer>(
        learning::LoadTorchLibrary().make_neural_initializer(config));
  };
  return info;
}

}  // namespace

InitializerInfo NeuralInitializerInfo() {
  return NeuralInfo(
      "neural", "Paper NEO: network-predicted (Q, T) from depth + inertial state, then optimized",
      true);
}

InitializerInfo NeuralRawInitializerInfo() {
  return NeuralInfo("neural-raw",
                    "NN-only planner: the network's (Q, T) flown as predicted, not optimized",
                    false);
}

}  // namespace warmstart
