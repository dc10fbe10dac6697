#include "initializers/multistart_initializer.h"

#include "planning/guess_shapes.h"
#include "planning/initializer_info.h"

namespace warmstart {

InitResult MultistartInitializer::Initialize(const Observation& obs, const Deadline&) const {
  InitResult result;
  result.status = InitStatus::kOk;
  Eigen::VectorXd durations;
  if (static_cast<int>(config_.duration_shares.size()) == obs.piece_count) {
    durations = Eigen::Map<const Eigen::VectorXd>(config_.duration_shares.data(),
                                                  obs.piece_count) * config_.duration_scale_s;
  } else {  // the baseline shape, with the same mean share as the configured one
    double mean_share = 0;
    for (double share : config_.duration_shares) mean_share += share;
    mean_share /= config_.duration_shares.size();
    durations = BaselineDurations(obs.piece_count,
                                 obs.piece_count * mean_share * config_.duration_scale_s);
  }
  const Eigen::MatrixXd straight = StraightWaypoints(obs);
  const Eigen::VectorXd left = LeftNormal(obs);
  for (double offset : config_.offsets_m) {
    InitialGuess guess;
    guess.waypoints = straight.colwise() + offset * left;
    guess.durations_s = ClampDurations(obs, durations);
    result.candidates.push_back(std::move(guess));
  }
  return result;
}

InitializerInfo MultistartInitializerInfo() {
  return MakeInitializerInfo<MultistartConfig, MultistartInitializer>(
      "multistart", "Paper expert: straight, left and right starts, the cheapest optimum wins");
}

}  // namespace warmstart
