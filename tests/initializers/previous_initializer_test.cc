#include "initializers/previous_initializer.h"

#include <gtest/gtest.h>

#include "planning/planner.h"
#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

TEST(PreviousTest, ReproducesTheOldTrajectorysFutureWhenNothingChanged) {
  const testing::DiscMap map({{2.5, 0.1, 0.4}});
  Observation first;
  first.map = &map;
  first.start.position = Eigen::Vector3d(0, 0, 2);
  first.start.velocity = Eigen::Vector3d(0.5, 0, 0);
  first.target.position = Eigen::Vector3d(5, 0, 2);
  first.target.velocity = Eigen::Vector3d(0.8, 0, 0);
  optimizer::MincoOptimizer optimizer{optimizer::OptimizerConfig{}};
  const PlanResult old_plan =
      Planner("uniform", std::make_unique<UniformInitializer>(), optimizer).Plan(first, Deadline::Never());
  ASSERT_TRUE(old_plan.ok);
  const Trajectory& old_trajectory = old_plan.trajectory;

  // One second later, same target: the warm start should be the old remainder.
  const double t0 = 1.0;
  Observation next = first;
  next.start = old_trajectory.StateAt(t0);
  next.previous = &old_trajectory;
  next.previous_time_at_start_s = t0;
  PreviousInitializer previous{PreviousConfig{}};
  const InitResult result = previous.Initialize(next, Deadline::Never());
  ASSERT_EQ(result.status, InitStatus::kOk);
  EXPECT_EQ(result.metrics.at("fallback_uniform"), 0);
  const InitialGuess& guess = result.candidates.front();
  EXPECT_NEAR(guess.durations_s.sum(), old_trajectory.duration_s() - t0, 1e-6);

  const Trajectory warm = optimizer::MakeTrajectory(ProblemFromObservation(next), guess);
  double worst = 0;
  for (double t = 0; t <= warm.duration_s(); t += 0.05) {
    worst = std::max(worst, (warm.Evaluate(t, 0) - old_trajectory.Evaluate(t0 + t, 0)).norm());
  }
  EXPECT_LT(worst, 0.05) << "the warm start strays from the old future by " << worst << " m";
}

TEST(PreviousTest, FallsBackToUniformWithoutAPreviousTrajectory) {
  const testing::DiscMap map({});
  Observation obs;
  obs.map = &map;
  obs.target.position = Eigen::Vector3d(5, 0, 0);
  PreviousInitializer previous{PreviousConfig{}};
  const InitResult result = previous.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.status, InitStatus::kOk);
  EXPECT_EQ(result.metrics.at("fallback_uniform"), 1);
  EXPECT_TRUE(result.candidates.front().waypoints.isApprox(
      UniformInitializer().Guess(obs).waypoints));
}

}  // namespace
}  // namespace warmstart
