#include "initializers/uniform_initializer.h"

#include <gtest/gtest.h>

#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

TEST(UniformTest, EvenWaypointsAndLongerEndPieces) {
  const testing::DiscMap map({});
  Observation obs;
  obs.map = &map;
  obs.target.position = Eigen::Vector3d(5, 0, 0);
  const InitialGuess guess = UniformInitializer().Guess(obs);
  EXPECT_NEAR(guess.waypoints(0, 0), 5.0 / 3, 1e-12);
  EXPECT_NEAR(guess.waypoints(0, 1), 10.0 / 3, 1e-12);
  EXPECT_NEAR(guess.durations_s.sum(), 5.0, 1e-12);  // distance / v_max
  EXPECT_NEAR(guess.durations_s(0), 1.5 * guess.durations_s(1), 1e-12);
  EXPECT_NEAR(guess.durations_s(2), 1.5 * guess.durations_s(1), 1e-12);
}

TEST(UniformTest, ConfiguredTotalDuration) {
  const testing::DiscMap map({});
  Observation obs;
  obs.map = &map;
  obs.target.position = Eigen::Vector3d(5, 0, 0);
  UniformConfig config;
  config.total_duration_s = 8;
  EXPECT_NEAR(UniformInitializer(config).Guess(obs).durations_s.sum(), 8.0, 1e-12);
}

}  // namespace
}  // namespace warmstart
