#include "optimizer/optimizer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "optimizer/minco.h"
#include "tests/support/disc_map.h"

namespace warmstart::optimizer {
namespace {

// Waypoints evenly spaced on the start-target segment, durations 1.5 : 1 : ... : 1.5 summing
// to distance / speed (the paper's baseline shape; the initializer lives in initializers/).
InitialGuess UniformGuess(const PlanningProblem& problem, double speed_mps) {
  const int m = problem.piece_count, dim = problem.dimension;
  const Eigen::VectorXd a = problem.start.position.head(dim), b = problem.target.position.head(dim);
  InitialGuess guess;
  guess.waypoints.resize(dim, m - 1);
  for (int i = 1; i < m; ++i) guess.waypoints.col(i - 1) = a + (b - a) * (double(i) / m);
  Eigen::VectorXd shares = Eigen::VectorXd::Ones(m);
  if (m >= 2) shares(0) = shares(m - 1) = 1.5;
  guess.durations_s = shares * ((b - a).norm() / speed_mps / shares.sum());
  return guess;
}

PlanningProblem StraightProblem(const MapView* map) {
  PlanningProblem problem;
  problem.start.position = Eigen::Vector3d(0, 0, 2);
  problem.start.velocity = Eigen::Vector3d(0.5, 0, 0);
  problem.target.position = Eigen::Vector3d(5, 0, 2);
  problem.target.velocity = Eigen::Vector3d(0.8, 0, 0);
  problem.piece_count = 3;
  problem.dimension = 2;
  problem.map = map;
  return problem;
}

TEST(OptimizerTest, SpatialOnlyFreeSpaceReproducesOnePieceMinimumJerk) {
  testing::DiscMap empty({});
  for (int dim : {2, 3}) {
    PlanningProblem problem = StraightProblem(&empty);
    problem.dimension = dim;
    problem.target.position = Eigen::Vector3d(5, 1, 2.5);
    problem.target.acceleration = Eigen::Vector3d(0.1, -0.2, 0);
    OptimizerConfig config;
    config.optimize_durations = false;
    config.cost.weight_dynamics = 0;
    config.solver.gradient_tolerance = 1e-10;
    config.solver.relative_cost_tolerance = 0;
    config.solver.past = 0;
    InitialGuess guess = UniformGuess(problem, 1.0);
    guess.waypoints.row(1).array() += 0.7;  // start away from the answer
    const double total_s = guess.durations_s.sum();

    MincoOptimizer optimizer(config);
    const CandidateResult result = optimizer.Solve(problem, guess);
    ASSERT_TRUE(result.stats.ok()) << result.stats.message;

    Minco one_piece;
    Eigen::MatrixXd head(dim, 3), tail(dim, 3);
    head << problem.start.position.head(dim), problem.start.velocity.head(dim),
        problem.start.acceleration.head(dim);
    tail << problem.target.position.head(dim), problem.target.velocity.head(dim),
        problem.target.acceleration.head(dim);
    one_piece.SetConditions(head, tail, 1);
    one_piece.SetParameters(Eigen::MatrixXd(dim, 0), Eigen::VectorXd::Constant(1, total_s));
    for (double t = 0; t <= total_s; t += 0.05) {
      const Eigen::VectorXd expected =
          one_piece.coefficients().transpose() * MonomialBasis(t, 0);
      const Eigen::VectorXd actual = result.trajectory.Evaluate(t, 0).head(dim);
      EXPECT_LT((actual - expected).norm(), 1e-6) << "t=" << t << " D=" << dim;
    }
  }
}

TEST(OptimizerTest, ObstacleOnTheStraightLineEndsCollisionFree) {
  testing::DiscMap map({{2.5, 0.05, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  MincoOptimizer optimizer(OptimizerConfig{});
  const InitialGuess guess = UniformGuess(problem, 1.0);
  ASSERT_GT(optimizer.Evaluate(problem, guess).obstacle, 0);  // the guess collides
  const CandidateResult result = optimizer.Solve(problem, guess);
  ASSERT_TRUE(result.stats.ok()) << result.stats.message;
  EXPECT_LT(result.stats.final.total, result.stats.initial.total);
  double min_clearance = 1e9;
  for (double t = 0; t <= result.trajectory.duration_s(); t += 0.01) {
    min_clearance = std::min(min_clearance, map.Distance(result.trajectory.Evaluate(t, 0), nullptr));
  }
  // A penalty method settles where the penalty's pull balances the rest of the cost: the
  // residual intrusion into the 0.7 m safety margin is a few centimetres at w_o = 10000.
  EXPECT_GT(min_clearance, 0.7 - 0.05);
  EXPECT_GT(result.stats.iterations, 0);
  EXPECT_GT(result.stats.evaluations, result.stats.iterations);
}

TEST(OptimizerTest, OptimizeKeepsTheCheapestCandidateAndRecordsEach) {
  testing::DiscMap map({{2.5, 0.0, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  MincoOptimizer optimizer(OptimizerConfig{});
  InitialGuess straight = UniformGuess(problem, 1.0);
  InitialGuess left = straight, right = straight;
  left.waypoints.row(1).array() += 0.8;
  right.waypoints.row(1).array() -= 0.8;
  InitialGuess broken = straight;
  broken.durations_s.resize(1);
  const OptimizeResult result = optimizer.Optimize(problem, {straight, left, right, broken});
  ASSERT_EQ(result.candidates.size(), 4u);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result.candidates[3].stats.status, SolveStatus::kInvalidInput);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(result.best().stats.final.total, result.candidates[i].stats.final.total);
  }
}

class NanMap : public testing::DiscMap {
 public:
  NanMap() : DiscMap({}) {}
  double Distance(const Eigen::Vector3d&, Eigen::Vector3d* gradient) const override {
    if (gradient) gradient->setZero();
    return std::nan("");
  }
};

// The first line search's trials are counted (points on the ray x0 - step grad) and the
// gradient norm at the guess is recorded: a guess closer to its optimum has a smaller gradient,
// while L-BFGS's first trial step always has length 1.
TEST(OptimizerTest, RecordsTheFirstLineSearchAndTheInitialGradient) {
  testing::DiscMap map({{2.5, 0.3, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  const MincoOptimizer optimizer(OptimizerConfig{});
  const CandidateResult far = optimizer.Solve(problem, UniformGuess(problem, 1.0));
  ASSERT_TRUE(far.stats.ok());
  EXPECT_GT(far.stats.initial_gradient_norm, 0);
  EXPECT_GE(far.stats.first_line_search_evaluations, 1);
  EXPECT_LT(far.stats.first_line_search_evaluations, far.stats.evaluations);
  // Started at its own optimum, the gradient is (nearly) zero.
  const CandidateResult again = optimizer.Solve(problem, far.solution);
  EXPECT_LT(again.stats.initial_gradient_norm, 0.05 * far.stats.initial_gradient_norm);
}

TEST(OptimizerTest, EverySolveSaysWhichTestStoppedIt) {
  testing::DiscMap map({{2.5, 0.3, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  OptimizerConfig config;
  const CandidateResult solved = MincoOptimizer(config).Solve(problem, UniformGuess(problem, 1.0));
  ASSERT_TRUE(solved.stats.ok());
  EXPECT_TRUE(solved.stats.stop_reason == StopReason::kGradient ||
              solved.stats.stop_reason == StopReason::kRelativeCost);
  config.solver.max_iterations = 2;
  const CandidateResult limited = MincoOptimizer(config).Solve(problem, UniformGuess(problem, 1.0));
  EXPECT_EQ(limited.stats.stop_reason, StopReason::kMaxIterations);
  EXPECT_EQ(limited.stats.status, SolveStatus::kMaxIterations);
  // A huge gradient tolerance is met at the first iterate after x0.
  config = OptimizerConfig{};
  config.solver.gradient_tolerance = 1e12;
  EXPECT_EQ(MincoOptimizer(config).Solve(problem, UniformGuess(problem, 1.0)).stats.stop_reason,
            StopReason::kGradient);
  InitialGuess bad = UniformGuess(problem, 1.0);
  bad.durations_s(0) = -1;
  EXPECT_EQ(MincoOptimizer(config).Solve(problem, bad).stats.stop_reason,
            StopReason::kInvalidInput);
}

TEST(OptimizerTest, TheReferenceSolverCountsIterationsAsSciPyDoes) {
  testing::DiscMap map({{2.5, 0.3, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  OptimizerConfig config;
  ApplyPreset(OptimizerPreset::kReference, &config);
  const CandidateResult result = MincoOptimizer(config).Solve(problem, UniformGuess(problem, 1.0));
  ASSERT_TRUE(result.stats.ok()) << result.stats.message;
  EXPECT_GT(result.stats.iterations, 0);
  EXPECT_GT(result.stats.evaluations, result.stats.iterations);
  EXPECT_FALSE(result.stats.message.empty());  // SciPy's wording of the reason
  // Started at its own result the solve stops at once or soon: fewer iterations.
  const CandidateResult again = MincoOptimizer(config).Solve(problem, result.solution);
  EXPECT_LT(again.stats.iterations, result.stats.iterations);
}

TEST(OptimizerTest, TheHistoryRecordsEveryIterateAndChangesNothing) {
  testing::DiscMap map({{2.5, 0.3, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  OptimizerConfig lbfgspp, scipy, scaled;
  ApplyPreset(OptimizerPreset::kReference, &scipy);
  scaled.solver.first_step = FirstStep::kScaled;
  for (const OptimizerConfig& config : {lbfgspp, scipy, scaled}) {
    MincoOptimizer plain(config), recording(config);
    recording.RecordHistory(true);
    const CandidateResult a = plain.Solve(problem, UniformGuess(problem, 1.0));
    const CandidateResult b = recording.Solve(problem, UniformGuess(problem, 1.0));
    ASSERT_TRUE(a.stats.ok() && b.stats.ok()) << b.stats.message;
    EXPECT_TRUE(a.stats.history.empty());
    // Bit for bit the same solve.
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
    EXPECT_EQ(a.stats.evaluations, b.stats.evaluations);
    EXPECT_EQ(a.stats.final.total, b.stats.final.total);
    EXPECT_EQ(a.solution.waypoints, b.solution.waypoints);
    EXPECT_EQ(a.solution.durations_s, b.solution.durations_s);
    // x0 and one entry per iteration, ending at the reported cost.
    const IterationHistory& h = b.stats.history;
    ASSERT_EQ(h.cost.size(), static_cast<size_t>(b.stats.iterations) + 1);
    ASSERT_EQ(h.gradient_norm.size(), h.cost.size());
    EXPECT_EQ(h.cost.front(), b.stats.initial.total);
    EXPECT_EQ(h.gradient_norm.front(), b.stats.initial_gradient_norm);
    EXPECT_EQ(h.cost.back(), b.stats.final.total);
    EXPECT_LT(h.cost.back(), h.cost.front());
  }
  // At the iteration limit too.
  OptimizerConfig limited;
  limited.solver.max_iterations = 3;
  MincoOptimizer recording(limited);
  recording.RecordHistory(true);
  const CandidateResult c = recording.Solve(problem, UniformGuess(problem, 1.0));
  EXPECT_EQ(c.stats.stop_reason, StopReason::kMaxIterations);
  EXPECT_EQ(c.stats.history.cost.size(), 4u);
  EXPECT_EQ(c.stats.history.cost.back(), c.stats.final.total);
}

TEST(OptimizerTest, AScaledFirstStepChangesTheTrialsNotTheOptimum) {
  testing::DiscMap map({{2.5, 0.3, 0.4}});
  const PlanningProblem problem = StraightProblem(&map);
  OptimizerConfig unit, scaled;
  scaled.solver.first_step = FirstStep::kScaled;
  unit.solver.gradient_tolerance = scaled.solver.gradient_tolerance = 1e-6;
  const CandidateResult a = MincoOptimizer(unit).Solve(problem, UniformGuess(problem, 1.0));
  const CandidateResult b = MincoOptimizer(scaled).Solve(problem, UniformGuess(problem, 1.0));
  ASSERT_TRUE(a.stats.ok() && b.stats.ok());
  EXPECT_NE(a.stats.evaluations, b.stats.evaluations);
  EXPECT_NEAR(a.stats.final.total, b.stats.final.total, 1e-3 * a.stats.final.total);
}

TEST(OptimizerTest, NonFiniteCostIsAStatusNotATrajectory) {
  NanMap map;
  const PlanningProblem problem = StraightProblem(&map);
  MincoOptimizer optimizer(OptimizerConfig{});
  const CandidateResult result = optimizer.Solve(problem, UniformGuess(problem, 1.0));
  EXPECT_EQ(result.stats.status, SolveStatus::kNonFiniteCost);
  EXPECT_TRUE(result.trajectory.empty());
  EXPECT_FALSE(optimizer.Optimize(problem, {UniformGuess(problem, 1.0)}).ok());
}

TEST(OptimizerTest, InvalidGuessesAreRejected) {
  testing::DiscMap map({});
  const PlanningProblem problem = StraightProblem(&map);
  MincoOptimizer optimizer(OptimizerConfig{});
  InitialGuess nan_guess = UniformGuess(problem, 1.0);
  nan_guess.waypoints(0, 0) = std::nan("");
  EXPECT_EQ(optimizer.Solve(problem, nan_guess).stats.status, SolveStatus::kInvalidInput);
  InitialGuess negative = UniformGuess(problem, 1.0);
  negative.durations_s(1) = -1;
  EXPECT_EQ(optimizer.Solve(problem, negative).stats.status, SolveStatus::kInvalidInput);
}

TEST(OptimizerTest, DurationsStayInsideTheTimeBounds) {
  testing::DiscMap map({});
  PlanningProblem problem = StraightProblem(&map);
  problem.target.position = Eigen::Vector3d(40, 0, 2);  // far: wants long pieces
  MincoOptimizer optimizer(OptimizerConfig{});
  InitialGuess guess = UniformGuess(problem, 1.0);  // 40 s total: beyond 3 x 5 s, clamped
  const CandidateResult result = optimizer.Solve(problem, guess);
  ASSERT_TRUE(result.stats.ok());
  EXPECT_GT(result.stats.clamped_durations, 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(result.solution.durations_s(i), 0.5);
    EXPECT_LT(result.solution.durations_s(i), 5.0);
  }
}

}  // namespace
}  // namespace warmstart::optimizer
