// Ground-truth queries on random-9 (24 obstacles): clearance, sphere collision, FCL distance.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "worlds/collision_world.h"
#include "worlds/scene_generator.h"

namespace {

std::vector<Eigen::Vector3d> QueryPoints(const warmstart::worlds::World& world) {
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) {
    p = Eigen::Vector3d(
        warmstart::worlds::UniformReal(rng, world.bounds.min.x(), world.bounds.max.x()),
        warmstart::worlds::UniformReal(rng, -5, 5), warmstart::worlds::UniformReal(rng, 1, 3));
  }
  return points;
}

// Times `query(world, point)` over 4096 random points of random-9, one point an iteration.
template <class Query>
void TimeQueries(benchmark::State& state, Query query) {
  const auto world = warmstart::worlds::GenerateScene("random-9", 1);
  warmstart::worlds::CollisionWorld cw(world);
  const auto points = QueryPoints(world);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(query(cw, points[i++ & 4095]));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ClearanceRandom9(benchmark::State& state) {
  TimeQueries(state, [](const auto& cw, const Eigen::Vector3d& p) { return cw.Clearance(p); });
}
BENCHMARK(BM_ClearanceRandom9)->Unit(benchmark::kNanosecond);

void BM_SphereCollidesRandom9(benchmark::State& state) {
  TimeQueries(state,
              [](const auto& cw, const Eigen::Vector3d& p) { return cw.SphereCollides(p, 0.3); });
}
BENCHMARK(BM_SphereCollidesRandom9)->Unit(benchmark::kNanosecond);

void BM_FclDistanceRandom9(benchmark::State& state) {
  TimeQueries(state, [](const auto& cw, const Eigen::Vector3d& p) { return cw.FclDistance(p); });
}
BENCHMARK(BM_FclDistanceRandom9)->Unit(benchmark::kMicrosecond);

// Rasterising the known map of random-9 at z = 2 m, 0.1 m cells (the optimizer team's use).
void BM_RasteriseRandom9(benchmark::State& state) {
  const auto world = warmstart::worlds::GenerateScene("random-9", 1);
  warmstart::worlds::CollisionWorld cw(world);
  const bool use_collision_world = state.range(0) == 1;
  const double res = 0.1;
  const int nx = static_cast<int>((world.bounds.max.x() - world.bounds.min.x()) / res);
  const int ny = static_cast<int>((world.bounds.max.y() - world.bounds.min.y()) / res);
  for (auto _ : state) {
    int occupied = 0;
    for (int ix = 0; ix < nx; ++ix) {
      for (int iy = 0; iy < ny; ++iy) {
        Eigen::Vector3d p(world.bounds.min.x() + (ix + 0.5) * res,
                          world.bounds.min.y() + (iy + 0.5) * res, 2.0);
        occupied += use_collision_world ? cw.Occupied(p) : warmstart::worlds::Occupied(world, p);
      }
    }
    benchmark::DoNotOptimize(occupied);
  }
  state.SetItemsProcessed(state.iterations() * nx * ny);
}
BENCHMARK(BM_RasteriseRandom9)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("collision_world")
    ->Unit(benchmark::kMillisecond);

void BM_GenerateRandom9(benchmark::State& state) {
  uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(warmstart::worlds::GenerateScene("random-9", seed++));
  }
}
BENCHMARK(BM_GenerateRandom9)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
