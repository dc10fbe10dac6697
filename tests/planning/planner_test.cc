#include "planning/planner.h"

#include <gtest/gtest.h>

#include "initializers/astar_initializer.h"
#include "initializers/multistart_initializer.h"
#include "initializers/uniform_initializer.h"
#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

Observation Problem(const MapView* map) {
  Observation obs;
  obs.map = map;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.target.position = Eigen::Vector3d(5, 0, 2);
  return obs;
}

TEST(PlannerTest, EveryCandidateIsOptimizedAndTheCheapestWins) {
  const testing::DiscMap map({{2.5, 0.0, 0.4}});
  Planner planner("multistart", std::make_unique<MultistartInitializer>(MultistartConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}));
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  ASSERT_TRUE(result.ok);
  ASSERT_EQ(result.optimization.candidates.size(), 3u);
  for (const auto& c : result.optimization.candidates) {
    EXPECT_LE(result.optimization.best().stats.final.total, c.stats.final.total);
  }
  EXPECT_FALSE(result.used_fallback);
  EXPECT_GE(result.total_wall_ms, result.opt_wall_ms);
}

TEST(PlannerTest, FailedInitializerFallsBackToUniformAndSaysSo) {
  // The target sits inside a closed ring: A* finds no path.
  std::vector<testing::DiscMap::Disc> ring;
  for (int k = 0; k < 24; ++k) {
    ring.push_back({5 + 1.2 * std::cos(k * M_PI / 12), 1.2 * std::sin(k * M_PI / 12), 0.3});
  }
  const testing::DiscMap map(ring);
  Planner planner("astar", std::make_unique<AstarInitializer>(AstarConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}));
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  EXPECT_EQ(result.init.status, InitStatus::kNoPath);
  EXPECT_TRUE(result.used_fallback);
  EXPECT_EQ(result.guesses.size(), 1u);
  EXPECT_TRUE(result.ok);
}

TEST(PlannerTest, WithoutOptimizationTheGuessIsTheTrajectory) {
  const testing::DiscMap map({});
  Planner planner("raw", std::make_unique<MultistartInitializer>(MultistartConfig{}),
                  optimizer::MincoOptimizer(optimizer::OptimizerConfig{}), /*optimize=*/false);
  const PlanResult result = planner.Plan(Problem(&map), Deadline::Never());
  ASSERT_TRUE(result.ok);
  EXPECT_TRUE(result.optimization.candidates.empty());
  EXPECT_NEAR(result.trajectory.duration_s(), 10.0, 1e-9);
}

RetryPolicy PaperRetry() {
  RetryPolicy retry;
  retry.enabled = true;
  return retry;
}

Planner UniformPlanner(RetryPolicy retry) {
  return Planner("uniform", std::make_unique<UniformInitializer>(UniformConfig{}),
                 optimizer::MincoOptimizer(optimizer::OptimizerConfig{}), true, retry);
}

// A pole exactly on the start-target line: the straight guess has no lateral gradient, so one
// solve converges straight through it (the case the reference planner's retry exists for).
TEST(PlannerRetryTest, HeadOnPoleIsRetriedFromPerturbedGuessesUntilClear) {
  const testing::DiscMap map({{2.5, 0.0, 0.4}});
  Observation obs = Problem(&map);
  obs.seed = 7;
  const double w_o = optimizer::OptimizerConfig{}.cost.weight_obstacle;

  const PlanResult once = UniformPlanner(RetryPolicy{}).Plan(obs, Deadline::Never());
  ASSERT_TRUE(once.ok);
  ASSERT_EQ(once.attempts.size(), 1u);
  EXPECT_GT(once.attempts[0].collision_cost, 10.0) << "the straight solve should stay in the pole";
  EXPECT_EQ(once.Iterations(), once.optimization.best().stats.iterations);

  const PlanResult retried = UniformPlanner(PaperRetry()).Plan(obs, Deadline::Never());
  ASSERT_TRUE(retried.ok);
  ASSERT_GE(retried.attempts.size(), 2u);
  ASSERT_LE(retried.attempts.size(), 5u);
  const AttemptStats& kept = retried.attempts[retried.kept_attempt];
  EXPECT_LE(kept.collision_cost, 10.0);
  EXPECT_NEAR(kept.collision_cost, w_o * retried.optimization.best().stats.final.obstacle, 1e-9);
  EXPECT_EQ(retried.kept_attempt, static_cast<int>(retried.attempts.size()) - 1)
      << "the loop stops at the first attempt within the tolerance";
  int iterations = 0, evaluations = 0;
  for (const auto& a : retried.attempts) {
    iterations += a.iterations;
    evaluations += a.evaluations;
  }
  EXPECT_EQ(retried.Iterations(), iterations);
  EXPECT_EQ(retried.Evaluations(), evaluations);
  EXPECT_GT(retried.Iterations(), once.Iterations());
  // The first attempt is the unperturbed solve.
  EXPECT_EQ(retried.attempts[0].iterations, once.attempts[0].iterations);
}

TEST(PlannerRetryTest, ClearSolveIsNotRetried) {
  const testing::DiscMap map({{2.5, 3.0, 0.4}});
  const PlanResult result = UniformPlanner(PaperRetry()).Plan(Problem(&map), Deadline::Never());
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(result.attempts.size(), 1u);
  EXPECT_LE(result.attempts[0].collision_cost, 10.0);
}

TEST(PlannerRetryTest, AttemptsAreBoundedAndDeterministicBySeed) {
  // Unreachable tolerance: every attempt is made.
  RetryPolicy retry = PaperRetry();
  retry.collision_cost_tol = 0;
  retry.attempts = 3;
  const testing::DiscMap map({{2.5, 0.0, 0.4}});
  Observation obs = Problem(&map);
  obs.seed = 11;
  const PlanResult a = UniformPlanner(retry).Plan(obs, Deadline::Never());
  const PlanResult b = UniformPlanner(retry).Plan(obs, Deadline::Never());
  ASSERT_EQ(a.attempts.size(), 3u);
  ASSERT_EQ(b.attempts.size(), 3u);
  for (size_t i = 0; i < a.attempts.size(); ++i) {
    EXPECT_EQ(a.attempts[i].iterations, b.attempts[i].iterations);
    EXPECT_EQ(a.attempts[i].collision_cost, b.attempts[i].collision_cost);
  }
  EXPECT_EQ(a.trajectory.Evaluate(1.0, 0), b.trajectory.Evaluate(1.0, 0));
}

TEST(PlannerRetryTest, PerturbationIsGaussianWithTheGivenSigmaAndSeeded) {
  const testing::DiscMap map({});
  Observation obs = Problem(&map);
  obs.piece_count = 3;
  const InitialGuess straight = UniformInitializer().Guess(obs);
  double sum = 0, sum_sq = 0;
  int n = 0;
  for (int attempt = 1; attempt <= 2000; ++attempt) {
    const InitialGuess g = PerturbedUniformGuess(obs, 0.5, attempt);
    ASSERT_EQ(g.waypoints.cols(), straight.waypoints.cols());
    EXPECT_EQ(g.durations_s, straight.durations_s);
    const Eigen::MatrixXd offset = g.waypoints - straight.waypoints;
    sum += offset.sum();
    sum_sq += offset.squaredNorm();
    n += static_cast<int>(offset.size());
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 0.5, 0.02);
  Observation other = obs;
  other.seed = obs.seed + 1;
  EXPECT_NE(PerturbedUniformGuess(obs, 0.5, 1).waypoints,
            PerturbedUniformGuess(other, 0.5, 1).waypoints);
  EXPECT_EQ(PerturbedUniformGuess(obs, 0.5, 1).waypoints,
            PerturbedUniformGuess(obs, 0.5, 1).waypoints);
}

}  // namespace
}  // namespace warmstart
