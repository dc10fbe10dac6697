// Depth rendering throughput: 640x480 of the poles scene from the start looking at the goal.
#include <benchmark/benchmark.h>

#include "sensors/depth_camera.h"
#include "worlds/scene_generator.h"

namespace {

void BM_RenderPoles640x480(benchmark::State& state) {
  const warmstart::worlds::World world = warmstart::worlds::GenerateScene("poles", 1);
  warmstart::sensors::CameraConfig config;
  config.num_threads = static_cast<int>(state.range(0));
  warmstart::sensors::DepthCamera camera(world, config);
  const Eigen::Vector3d to_goal = world.goal - world.start;
  const Eigen::Isometry3d pose =
      warmstart::sensors::PoseFromYaw(world.start, std::atan2(to_goal.y(), to_goal.x()));
  double hit_fraction = 0;
  for (auto _ : state) {
    warmstart::DepthImage image = camera.Render(pose, 0.0);
    hit_fraction = warmstart::sensors::HitFraction(image);
    benchmark::DoNotOptimize(image.depth_m.data());
  }
  const double rays = 640.0 * 480.0;
  state.counters["rays_per_s"] =
      benchmark::Counter(rays, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["hit_fraction"] = hit_fraction;
}
BENCHMARK(BM_RenderPoles640x480)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BuildScene(benchmark::State& state) {
  const warmstart::worlds::World world = warmstart::worlds::GenerateScene("random-9", 1);
  for (auto _ : state) {
    warmstart::sensors::DepthCamera camera(world);
    benchmark::DoNotOptimize(&camera);
  }
}
BENCHMARK(BM_BuildScene)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
