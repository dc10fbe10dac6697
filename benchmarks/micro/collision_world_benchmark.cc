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

void BM_ClearanceRandom9(benchmark::State& state) {
  const auto world = warmstart::worlds::GenerateScene("random-9", 1);
  warmstart::worlds::CollisionWorld cw(world);
  const auto points = QueryPoints(world);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cw.Clearance(points[i++ & 4095]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClearanceRandom9)->Unit(benchmark::kNanosecond);

void BM_SphereCollidesRandom9(benchmark::State& state) {
  const auto world = warmstart::worlds::GenerateScene("random-9", 1);
  warmstart::worlds::CollisionWorld cw(world);
  const auto points = QueryPoints(world);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cw.SphereCollides(points[i++ & 4095], 0.3));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SphereCollidesRandom9)->Unit(benchmark::kNanosecond);

void BM_FclDistanceRandom9(benchmark::State& state) {
  const auto world = warmstart::worlds::GenerateScene("random-9", 1);
  warmstart::worlds::CollisionWorld cw(world);
  const auto points = QueryPoints(world);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cw.FclDistance(points[i++ & 4095]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FclDistanceRandom9)->Unit(benchmark::kMicrosecond);

void BM_GenerateRandom9(benchmark::State& state) {
  uint64_t seed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(warmstart::worlds::GenerateScene("random-9", seed++));
  }
}
BENCHMARK(BM_GenerateRandom9)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
