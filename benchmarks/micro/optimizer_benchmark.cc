// Micro-benchmarks of the optimizer: MINCO coefficients + gradient propagation, and a full solve
// of the paper problem (M = 3, D = 2, 32 samples a piece, uniform guess).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>

#include "optimizer/minco.h"
#include "optimizer/optimizer.h"
#include "planning/guess_shapes.h"
#include "worlds/known_map.h"
#include "worlds/scene_generator.h"

namespace {

using warmstart::optimizer::Minco;

void BM_MincoCoefficientsAndGradient(benchmark::State& state) {
  const int pieces = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::MatrixXd head = Eigen::MatrixXd::Zero(2, 3), tail = Eigen::MatrixXd::Zero(2, 3);
  tail(0, 0) = pieces;
  Eigen::MatrixXd waypoints(2, pieces - 1);
  for (int i = 0; i + 1 < pieces; ++i) waypoints.col(i) << i + 1 + 0.2 * unit(rng), unit(rng);
  Eigen::VectorXd durations = Eigen::VectorXd::Constant(pieces, 1.0);
  Eigen::MatrixXd grad_c = Eigen::MatrixXd::Random(6 * pieces, 2);
  Eigen::VectorXd grad_t = Eigen::VectorXd::Random(pieces);
  Eigen::MatrixXd grad_q;
  Eigen::VectorXd grad_total_t;
  Minco minco;
  minco.SetConditions(head, tail, pieces);
  for (auto _ : state) {
    minco.SetParameters(waypoints, durations);
    minco.PropagateGradient(grad_c, grad_t, &grad_q, &grad_total_t);
    benchmark::DoNotOptimize(grad_q.data());
    benchmark::DoNotOptimize(grad_total_t.data());
  }
  state.SetComplexityN(pieces);
}
BENCHMARK(BM_MincoCoefficientsAndGradient)->Arg(3)->Arg(10)->Arg(30)->Arg(100)->Complexity();

// The paper problem: M = 3, D = 2, 32 samples a piece, a poles map, the uniform guess, over a
// set of replanning-like problems (5 m hops along the start-goal line through scene 1).
void BM_SolvePaperProblemPoles(benchmark::State& state) {
  using namespace warmstart;
  const worlds::World world = worlds::GenerateScene("poles", 1);
  const auto map = worlds::MakeKnownMap(world, worlds::KnownMapConfig{});
  const optimizer::MincoOptimizer solver{optimizer::OptimizerConfig{}};
  std::vector<optimizer::PlanningProblem> problems;
  for (double x = 0; x + 5 <= 30; x += 1.0) {
    optimizer::PlanningProblem p;
    p.start.position = Eigen::Vector3d(x, 0, 2);
    p.start.velocity = Eigen::Vector3d(0.8, 0, 0);
    p.target.position = Eigen::Vector3d(x + 5, 0, 2);
    p.target.velocity = Eigen::Vector3d(0.8, 0, 0);
    p.map = map.get();
    if (map->Distance(p.start.position, nullptr) < 0.3) continue;
    if (map->Distance(p.target.position, nullptr) < 0.3) continue;
    problems.push_back(p);
  }
  std::vector<InitialGuess> guesses;
  for (const auto& p : problems) {
    Observation obs;
    obs.start = p.start;
    obs.target = p.target;
    guesses.push_back(UniformGuess(obs));
  }
  size_t i = 0;
  int64_t iterations = 0, evaluations = 0, first_line_search = 0;
  for (auto _ : state) {
    const size_t k = i++ % problems.size();
    const auto result = solver.Solve(problems[k], guesses[k]);
    iterations += result.stats.iterations;
    evaluations += result.stats.evaluations;
    first_line_search += result.stats.first_line_search_evaluations;
    benchmark::DoNotOptimize(result.stats.final.total);
  }
  state.counters["problems"] = static_cast<double>(problems.size());
  state.counters["mean_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  // Cost evaluations per L-BFGS iteration (1 + the line search's extra trial points), and the
  // trial points of the first line search, whose first step is always of length 1.
  state.counters["evaluations_per_iteration"] =
      static_cast<double>(evaluations) / static_cast<double>(std::max<int64_t>(1, iterations));
  state.counters["first_line_search_evaluations"] = benchmark::Counter(
      static_cast<double>(first_line_search), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SolvePaperProblemPoles)->Unit(benchmark::kMicrosecond)->Repetitions(5)
    ->ReportAggregatesOnly(true);

// One cost + gradient evaluation of the paper problem (the unit of work L-BFGS repeats).
void BM_CostEvaluationPoles(benchmark::State& state) {
  using namespace warmstart;
  const worlds::World world = worlds::GenerateScene("poles", 1);
  const auto map = worlds::MakeKnownMap(world, worlds::KnownMapConfig{});
  optimizer::Minco minco;
  Eigen::MatrixXd head = Eigen::MatrixXd::Zero(2, 3), tail = Eigen::MatrixXd::Zero(2, 3);
  head.col(0) << 11, 0;
  head.col(1) << 0.8, 0;
  tail.col(0) << 16, 0;
  tail.col(1) << 0.8, 0;
  minco.SetConditions(head, tail, 3);
  Eigen::MatrixXd q(2, 2);
  q << 12.7, 14.3, 0.2, 0.2;
  minco.SetParameters(q, Eigen::Vector3d(1.875, 1.25, 1.875));
  const optimizer::CostEvaluator evaluator(optimizer::CostConfig{}, map.get(), 2.0);
  Eigen::MatrixXd grad_c;
  Eigen::VectorXd grad_t;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluator.Evaluate(minco, &grad_c, &grad_t).total);
  }
}
BENCHMARK(BM_CostEvaluationPoles);

}  // namespace

BENCHMARK_MAIN();
