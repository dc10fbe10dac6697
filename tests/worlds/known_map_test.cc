#include "worlds/known_map.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "worlds/scene_generator.h"

namespace warmstart::worlds {
namespace {

TEST(KnownMapTest, DistanceFollowsTheTrueCrossSectionWithinACell) {
  const World world = GenerateScene("poles", 1);
  const auto map = MakeKnownMap(world, KnownMapConfig{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(1, 25), y(-5, 5);
  int inside = 0;
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector2d xy(x(rng), y(rng));
    const double truth = SignedDistanceAtAltitude(world, xy, 2.0);
    const double known = map->Distance(Eigen::Vector3d(xy.x(), xy.y(), 2.0), nullptr);
    if (truth > 3.0) continue;  // far field: both are large
    EXPECT_NEAR(known, truth, 0.1) << "at " << xy.transpose();
    if (truth < -0.15) {
      EXPECT_LT(known, 0);
      ++inside;
    }
  }
  EXPECT_GT(inside, 10);  // the test did look inside obstacles
}

TEST(KnownMapTest, GradientPointsAwayFromTheNearestObstacle) {
  const World world = GenerateScene("random-9", 2);
  const auto map = MakeKnownMap(world, KnownMapConfig{});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> x(3, 27), y(-5, 5);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p(x(rng), y(rng), 2.0);
    // Away from the medial axis between two obstacles, where the direction is ambiguous.
    std::vector<double> per_obstacle;
    for (const auto& o : world.obstacles) {
      per_obstacle.push_back(SignedDistanceAtAltitude(o, p.head<2>(), 2.0));
    }
    std::sort(per_obstacle.begin(), per_obstacle.end());
    const double truth = per_obstacle[0];
    if (truth < 0.3 || truth > 1.5 || per_obstacle[1] < truth + 0.3) continue;
    Eigen::Vector3d gradient;
    map->Distance(p, &gradient);
    const double h = 1e-3;
    const Eigen::Vector2d fd((SignedDistanceAtAltitude(world, p.head<2>() + Eigen::Vector2d(h, 0), 2) -
                              SignedDistanceAtAltitude(world, p.head<2>() - Eigen::Vector2d(h, 0), 2)) / (2 * h),
                             (SignedDistanceAtAltitude(world, p.head<2>() + Eigen::Vector2d(0, h), 2) -
                              SignedDistanceAtAltitude(world, p.head<2>() - Eigen::Vector2d(0, h), 2)) / (2 * h));
    EXPECT_GT(gradient.head<2>().normalized().dot(fd.normalized()), 0.8) << p.transpose();
  }
}

}  // namespace
}  // namespace warmstart::worlds
