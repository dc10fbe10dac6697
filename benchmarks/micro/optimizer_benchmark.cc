// Micro-benchmarks of the optimizer: MINCO coefficients + gradient propagation, and a full solve
// of the paper problem (M = 3, D = 2, 32 samples a piece, uniform guess).
#include <benchmark/benchmark.h>

#include <random>

#include "optimizer/minco.h"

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

}  // namespace

BENCHMARK_MAIN();
