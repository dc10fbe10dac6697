// The stress generator against its documented problem kinds, and a small stress run through every
// registered initializer.
#include "apps/builtin_initializers.h"
#include "benchmarks/stress/stress.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planning/registry.h"
#include "worlds/world.h"

namespace warmstart::stress {
namespace {

constexpr double kMaxSpeedMps = 1.0, kSafeDistanceM = 0.7;

TEST(StressProblemTest, EveryKindHasItsDocumentedShape) {
  int blocked = 0, behind_wall = 0;
  for (int i = 0; i < 700; ++i) {
    const worlds::World world = StressWorld(3, i / kProblemsPerWorld);
    const StressProblem p = DrawProblem(3, i, world, kMaxSpeedMps, kSafeDistanceM);
    SCOPED_TRACE(std::string(ToString(p.kind)) + " #" + std::to_string(i));
    EXPECT_EQ(static_cast<int>(p.kind), i % kProblemKindCount);
    EXPECT_EQ(p.dimension, p.kind == ProblemKind::kThreeD ? 3 : 2);
    EXPECT_TRUE(p.start.position.allFinite() && p.target.position.allFinite());
    if (p.dimension == 2) {
      EXPECT_EQ(p.start.position.z(), p.target.position.z());
      EXPECT_EQ(p.start.velocity.z(), 0.0);
      EXPECT_EQ(p.target.velocity.z(), 0.0);
    }
    EXPECT_LE(p.start.velocity.norm(), kMaxSpeedMps + 1e-12);
    EXPECT_LE(p.target.velocity.norm(), kMaxSpeedMps + 1e-12);
    const double start_clearance = worlds::SignedDistance(world, p.start.position);
    switch (p.kind) {
      case ProblemKind::kOnTarget:
        EXPECT_EQ(p.start.position, p.target.position);
        break;
      case ProblemKind::kTiny:
        EXPECT_NEAR((p.target.position - p.start.position).norm(), 1e-6, 1e-12);
        break;
      case ProblemKind::kInMargin:
        EXPECT_GT(start_clearance, 0.0);
        EXPECT_LT(start_clearance, kSafeDistanceM);
        break;
      case ProblemKind::kAtLimit:
        EXPECT_NEAR(p.start.velocity.norm(), kMaxSpeedMps, 1e-12);
        EXPECT_NEAR(p.target.velocity.norm(), kMaxSpeedMps, 1e-12);
        break;
      case ProblemKind::kBehindWall: {
        ++behind_wall;
        const Eigen::Vector3d a = p.start.position, b = p.target.position;
        for (int k = 0; k <= 200; ++k) {
          if (worlds::SignedDistance(world, a + (b - a) * (k / 200.0)) < 0) {
            ++blocked;
            break;
          }
        }
        break;
      }
      default:
        EXPECT_GT(start_clearance, 0.3);
    }
  }
  EXPECT_GE(blocked, behind_wall * 9 / 10);  // a wall across the line, almost always
}

TEST(StressProblemTest, DeterministicBySeed) {
  const worlds::World a = StressWorld(5, 3), b = StressWorld(5, 3), c = StressWorld(6, 3);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  EXPECT_EQ(worlds::SignedDistance(a, {10, 0, 2}), worlds::SignedDistance(b, {10, 0, 2}));
  EXPECT_NE(worlds::SignedDistance(a, {10, 0, 2}), worlds::SignedDistance(c, {10, 0, 2}));
  const StressProblem p = DrawProblem(5, 77, a, kMaxSpeedMps, kSafeDistanceM);
  const StressProblem q = DrawProblem(5, 77, a, kMaxSpeedMps, kSafeDistanceM);
  EXPECT_EQ(p.start.position, q.start.position);
  EXPECT_EQ(p.target.velocity, q.target.velocity);
}

TEST(StressRunTest, EveryInitializerEndsCleanAndJobsDoNotChangeTheCounts) {
  InitializerRegistry registry;
  RegisterBuiltinInitializers(&registry);
  StressOptions options;
  options.problems = 2 * kProblemsPerWorld + 10;
  options.seed = 11;
  const StressReport one = RunStress(registry, options);
  options.jobs = 2;
  const StressReport two = RunStress(registry, options);
  EXPECT_TRUE(one.clean()) << FormatReport(one);
  for (const auto& [name, c] : one.by_initializer) {
    SCOPED_TRACE(name);
    EXPECT_EQ(c.solves, options.problems);
    int rejected = 0;
    for (const auto& [reason, n] : c.by_rejection) rejected += n;
    EXPECT_EQ(c.accepted + rejected, c.solves);
    // OMPL's planners stop at a wall-clock budget, so their results may depend on the load.
    if (name == "ompl") continue;
    const InitializerCounts& d = two.by_initializer.at(name);
    EXPECT_EQ(c.accepted, d.accepted);
    EXPECT_EQ(c.by_rejection, d.by_rejection);
    EXPECT_EQ(c.by_status, d.by_status);
  }
  EXPECT_EQ(ToJson(one)["schema"], "warmstart.stress/1");
}

}  // namespace
}  // namespace warmstart::stress
