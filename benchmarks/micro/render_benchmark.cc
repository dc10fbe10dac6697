// Depth rendering throughput: 640x480 of the poles scene from the start looking at the goal,
// and of a 200,000-triangle mesh forest.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "common/math_constants.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "worlds/scene_generator.h"
#include "worlds/triangle_mesh.h"

namespace {

using warmstart::kPi;

// A closed UV sphere of radius r at c: `slices` around, `stacks` from pole to pole,
// 2 * slices * (stacks - 1) triangles.
void AddUvSphere(const Eigen::Vector3d& c, double r, int slices, int stacks,
                 warmstart::worlds::TriangleMesh* mesh) {
  const int first = static_cast<int>(mesh->vertices.size());
  mesh->vertices.push_back(c + Eigen::Vector3d(0, 0, -r));
  for (int i = 1; i < stacks; ++i) {
    const double theta = kPi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double phi = 2 * kPi * j / slices;
      mesh->vertices.push_back(c + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                       std::sin(theta) * std::sin(phi),
                                                       -std::cos(theta)));
    }
  }
  mesh->vertices.push_back(c + Eigen::Vector3d(0, 0, r));
  const int top = static_cast<int>(mesh->vertices.size()) - 1;
  auto ring = [&](int i, int j) { return first + 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) {
    mesh->triangles.emplace_back(first, ring(1, j + 1), ring(1, j));
    mesh->triangles.emplace_back(top, ring(stacks - 1, j), ring(stacks - 1, j + 1));
  }
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      mesh->triangles.emplace_back(ring(i, j), ring(i, j + 1), ring(i + 1, j + 1));
      mesh->triangles.emplace_back(ring(i, j), ring(i + 1, j + 1), ring(i + 1, j));
    }
  }
}

// 100 spheres of 2,000 triangles each (200,000 in all) on a 10 x 10 grid ahead of the camera,
// plus the primitives of the poles scene (analytic user geometry in the same Embree scene).
warmstart::worlds::World MeshForest() {
  warmstart::worlds::TriangleMesh mesh;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      AddUvSphere(Eigen::Vector3d(3 + 3.0 * i, -13.5 + 3.0 * j, 2), 1.0, 40, 26, &mesh);
    }
  }
  warmstart::worlds::MeshObstacle obstacle;
  obstacle.file = "in-memory forest";
  obstacle.solid = std::make_shared<const warmstart::worlds::MeshSolid>(std::move(mesh));
  warmstart::worlds::World world = warmstart::worlds::GenerateScene("poles", 1);
  world.obstacles.push_back(obstacle);
  return world;
}

// Renders `world` 640x480 (or `config`'s size) from `pose` with state.range(0) threads, one image
// an iteration; state.range(1) = 1 traces through Embree even without meshes.
void TimeRender(benchmark::State& state, const warmstart::worlds::World& world,
                const Eigen::Isometry3d& pose, warmstart::sensors::CameraConfig config = {},
                const warmstart::sensors::TraceRegion* region = nullptr) {
  config.num_threads = static_cast<int>(state.range(0));
  config.embree_always = state.range(1) != 0;
  warmstart::sensors::DepthCamera camera(world, config);
  double hit_fraction = 0;
  for (auto _ : state) {
    warmstart::DepthImage image = camera.Render(pose, 0.0, region);
    hit_fraction = warmstart::sensors::HitFraction(image);
    benchmark::DoNotOptimize(image.depth_m.data());
  }
  state.counters["fps"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["hit_fraction"] = hit_fraction;
}

// One and two render threads, timed in real time (the threads' CPU time would not add up), with
// the default tracer and through Embree.
void OneAndTwoThreads(benchmark::internal::Benchmark* b) {
  b->ArgsProduct({{1, 2}, {0, 1}})
      ->ArgNames({"threads", "embree"})
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

void BM_RenderMeshForest640x480(benchmark::State& state) {
  const warmstart::worlds::World world = MeshForest();
  TimeRender(state, world, warmstart::sensors::PoseFromYaw(Eigen::Vector3d(0, 0, 2), 0));
  state.counters["triangles"] = static_cast<double>(
      std::get<warmstart::worlds::MeshObstacle>(world.obstacles.back()).solid->mesh().triangles.size());
}
BENCHMARK(BM_RenderMeshForest640x480)->Apply(OneAndTwoThreads);

void BM_RenderPoles640x480(benchmark::State& state) {
  const warmstart::worlds::World world = warmstart::worlds::GenerateScene("poles", 1);
  const Eigen::Vector3d to_goal = world.goal - world.start;
  TimeRender(state, world,
             warmstart::sensors::PoseFromYaw(world.start, std::atan2(to_goal.y(), to_goal.x())));
  state.counters["rays_per_s"] =
      benchmark::Counter(640.0 * 480.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RenderPoles640x480)->Apply(OneAndTwoThreads);

// A flight's map camera: 320x240, tracing only the default map's region (the band, 6 m).
void BM_MapViewPoles320x240(benchmark::State& state) {
  const warmstart::worlds::World world = warmstart::worlds::GenerateScene("poles", 1);
  const Eigen::Vector3d to_goal = world.goal - world.start;
  warmstart::sensors::CameraConfig config;
  config.width_px = 320;
  config.height_px = 240;
  const warmstart::sensors::TraceRegion region = warmstart::sensors::MapTraceRegion(
      warmstart::mapping::OccupancyMap(warmstart::mapping::MappingConfig{}));
  TimeRender(state, world,
             warmstart::sensors::PoseFromYaw(world.start, std::atan2(to_goal.y(), to_goal.x())),
             config, &region);
}
BENCHMARK(BM_MapViewPoles320x240)
    ->ArgsProduct({{1}, {0, 1}})
    ->ArgNames({"threads", "embree"})
    ->Unit(benchmark::kMicrosecond);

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
