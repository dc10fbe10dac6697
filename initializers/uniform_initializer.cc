#include "initializers/uniform_initializer.h"

#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"

namespace warmstart {

InitialGuess UniformInitializer::Guess(const Observation& obs) const {
  return UniformGuess(obs, config_.total_duration_s);
}

InitResult UniformInitializer::Initialize(const Observation& obs, const Deadline&) const {
  // Constant time: the deadline cannot expire inside; always answer.
  InitResult result;
  result.status = InitStatus::kOk;
  result.candidates.push_back(Guess(obs));
  return result;
}

InitializerInfo UniformInitializerInfo() {
  return MakeInitializerInfo<UniformConfig, UniformInitializer>(
      "uniform", "Paper Baseline: straight-line waypoints, durations from distance / v_max");
}

}  // namespace warmstart
