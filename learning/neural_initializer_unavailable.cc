// Built instead of neural_initializer.cc when libtorch was not found: the entries exist (so
// names, configs and sweeps stay stable) but are marked unavailable.
#include <stdexcept>

#include "learning/neural_initializer.h"

namespace warmstart {
namespace {

InitializerInfo Unavailable(std::string name, std::string summary, bool optimize) {
  InitializerInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.default_config = WriteJson(NeuralConfig{});
  info.available = false;
  info.unavailable_reason = "warmstart was built without libtorch";
  info.optimize_candidates = optimize;
  info.factory = [](const nlohmann::json&, const std::string&) -> std::unique_ptr<Initializer> {
    throw std::logic_error("neural initializer built without libtorch");
  };
  return info;
}

}  // namespace

InitializerInfo NeuralInitializerInfo() {
  return Unavailable("neural", "Paper NEO (needs libtorch)", true);
}

InitializerInfo NeuralRawInitializerInfo() {
  return Unavailable("neural-raw", "NN-only planner (needs libtorch)", false);
}

}  // namespace warmstart
