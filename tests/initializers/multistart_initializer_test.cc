#include "initializers/multistart_initializer.h"

#include <gtest/gtest.h>

#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

TEST(MultistartTest, StraightLeftAndRightWithTheExpertDurations) {
  const testing::DiscMap map({});
  Observation obs;
  obs.map = &map;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.target.position = Eigen::Vector3d(0, 6, 2);  // heading +y: left is -x
  MultistartInitializer multistart{MultistartConfig{}};
  const InitResult result = multistart.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.candidates.size(), 3u);
  const auto& straight = result.candidates[0].waypoints;
  const auto& left = result.candidates[1].waypoints;
  const auto& right = result.candidates[2].waypoints;
  EXPECT_TRUE(straight.isApprox((Eigen::MatrixXd(2, 2) << 0, 0, 2, 4).finished()));
  EXPECT_TRUE(left.isApprox((Eigen::MatrixXd(2, 2) << -0.6, -0.6, 2, 4).finished()));
  EXPECT_TRUE(right.isApprox((Eigen::MatrixXd(2, 2) << 0.6, 0.6, 2, 4).finished()));
  for (const auto& c : result.candidates) {
    EXPECT_TRUE(c.durations_s.isApprox(Eigen::Vector3d(3.75, 2.5, 3.75)));
  }
}

TEST(MultistartTest, KStartGeneralisation) {
  const testing::DiscMap map({});
  Observation obs;
  obs.map = &map;
  obs.target.position = Eigen::Vector3d(5, 0, 0);
  MultistartConfig config;
  config.offsets_m = {0, 0.5, -0.5, 1.0, -1.0};
  MultistartInitializer multistart(config);
  const InitResult result = multistart.Initialize(obs, Deadline::Never());
  ASSERT_EQ(result.candidates.size(), 5u);
  EXPECT_NEAR(result.candidates[3].waypoints(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(result.candidates[4].waypoints(1, 1), -1.0, 1e-12);
}

}  // namespace
}  // namespace warmstart
