#include "initializers/uniform_initializer.h"

#include "initializers/guess_shapes.h"
#include "initializers/initializer_info.h"

namespace warmstart {

InitialGuess UniformInitializer::Guess(const Observation& obs) const {
  const double distance =
      (obs.target.position - obs.start.position).head(obs.dimension).norm();
  const double total =
      config_.total_duration_s > 0 ? config_.total_duration_s : distance / obs.max_speed_mps;
  InitialGuess guess;
  guess.waypoints = StraightWaypoints(obs);
  guess.durations_s = ClampDurations(obs, BaselineDurations(obs.piece_count, total));
  return guess;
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
