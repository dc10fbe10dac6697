// Mapping micro-benchmarks: one 640x480 depth frame (stride 2) of a cluttered scene integrated
// plus the ESDF update, 2D and 3D; full distance transforms; Distance + gradient queries.

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "mapping/esdf.h"
#include "mapping/occupancy_map.h"
#include "tests/mapping/synthetic_depth.h"

namespace warmstart::mapping {
namespace {

using testing::Box;

// A poles-like scene: 1 x 1 m boxes and thin walls, 3.4 - 6.3 m tall, in x 2..24, y -6..6.
std::vector<Box> ClutteredScene() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(2.0, 24.0), y(-6.0, 6.0), h(3.4, 6.3), w(0.3, 1.0);
  std::vector<Box> boxes;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d c(x(rng), y(rng), 0.0);
    const double sx = w(rng), sy = w(rng);
    boxes.push_back(
        {c - Eigen::Vector3d(sx / 2, sy / 2, 0), c + Eigen::Vector3d(sx / 2, sy / 2, h(rng))});
  }
  boxes.push_back({Eigen::Vector3d(-5, -12, -1), Eigen::Vector3d(35, 12, 0)});  // the ground
  return boxes;
}

struct Frame {
  DepthImage depth;
  Eigen::Isometry3d pose;
};

// Frames along a path forward through the scene, yaw swinging.
const std::vector<Frame>& Frames() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out;
    const std::vector<Box> scene = ClutteredScene();
    for (int i = 0; i < 24; ++i) {
      Frame f;
      f.pose = testing::CameraPose(Eigen::Vector3d(0.25 * i, 0.3 * std::sin(0.4 * i), 2.0),
                                   0.35 * std::sin(0.3 * i));
      f.depth = testing::RenderBoxes(testing::D435Intrinsics(), f.pose, scene);
      out.push_back(std::move(f));
    }
    return out;
  }();
  return frames;
}

MappingConfig Config(MapLayout layout, UnknownPolicy policy = UnknownPolicy::kFree) {
  MappingConfig c;
  c.layout = layout;
  c.unknown_policy = policy;
  return c;
}

void ReportStats(benchmark::State& state, const IntegrationStats& s) {
  state.counters["rays"] = static_cast<double>(s.rays);
  state.counters["rays_traced"] = static_cast<double>(s.rays_traced);
  state.counters["esdf_cells"] = static_cast<double>(s.esdf_region.num_cells());
  state.counters["raycast_ms"] = s.raycast_ms;
  state.counters["esdf_ms"] = s.esdf_ms;
  state.counters["publish_ms"] = s.publish_ms;
}

// The first frame into an empty map: every observed cell changes.
void BM_IntegrateFirstFrame(benchmark::State& state, MapLayout layout, UnknownPolicy policy) {
  const Frame& f = Frames()[4];
  IntegrationStats stats;
  for (auto _ : state) {
    state.PauseTiming();
    auto map = std::make_unique<OccupancyMap>(Config(layout, policy));
    state.ResumeTiming();
    stats = map->Integrate(f.depth, f.pose);
    state.PauseTiming();
    map.reset();
    state.ResumeTiming();
  }
  ReportStats(state, stats);
}

// Successive frames of a moving camera into one map (the steady state of a flight).
void BM_IntegrateMoving(benchmark::State& state, MapLayout layout, UnknownPolicy policy) {
  const std::vector<Frame>& frames = Frames();
  auto map = std::make_unique<OccupancyMap>(Config(layout, policy));
  size_t i = 0;
  IntegrationStats stats;
  for (auto _ : state) {
    if (i == frames.size()) {  // start a new flight
      state.PauseTiming();
      map = std::make_unique<OccupancyMap>(Config(layout, policy));
      i = 0;
      state.ResumeTiming();
    }
    stats = map->Integrate(frames[i].depth, frames[i].pose);
    ++i;
  }
  ReportStats(state, stats);
}

BENCHMARK_CAPTURE(BM_IntegrateFirstFrame, 2d, MapLayout::k2d, UnknownPolicy::kFree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateMoving, 2d, MapLayout::k2d, UnknownPolicy::kFree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateMoving, 2d_optimistic, MapLayout::k2d,
                  UnknownPolicy::kOptimisticWithinView)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateFirstFrame, 3d, MapLayout::k3d, UnknownPolicy::kFree)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20);
BENCHMARK_CAPTURE(BM_IntegrateMoving, 3d, MapLayout::k3d, UnknownPolicy::kFree)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IntegrateMoving, 3d_optimistic, MapLayout::k3d,
                  UnknownPolicy::kOptimisticWithinView)
    ->Unit(benchmark::kMillisecond);

GridGeometry Geometry(bool is_3d) {
  GridGeometry g;
  g.origin_m = Eigen::Vector3d(-5, -12, 0);
  g.resolution_m = 0.1;
  g.size_cells = Eigen::Vector3i(400, 240, is_3d ? 40 : 1);
  return g;
}

std::vector<uint8_t> RandomObstacles(const GridGeometry& g) {
  std::mt19937 rng(3);
  std::bernoulli_distribution occupied(0.02);
  std::vector<uint8_t> grid(g.num_cells());
  for (auto& c : grid) c = occupied(rng);
  return grid;
}

// The full signed transform of a 400 x 240 (x 40) grid.
void BM_EsdfFull(benchmark::State& state, bool is_3d) {
  const GridGeometry g = Geometry(is_3d);
  EsdfMap map(g, RandomObstacles(g));
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.RecomputeDistances(CellBox::All(g)));
  }
}
BENCHMARK_CAPTURE(BM_EsdfFull, 2d_400x240, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EsdfFull, 3d_400x240x40, true)->Unit(benchmark::kMillisecond);

// Distance + gradient at random points of a mapped snapshot.
void BM_DistanceQuery(benchmark::State& state, MapLayout layout) {
  OccupancyMap map(Config(layout));
  for (const Frame& f : Frames()) map.Integrate(f.depth, f.pose);
  const std::shared_ptr<const EsdfSnapshot> snapshot = map.Snapshot();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0, 10), y(-5, 5), z(1, 3);
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) p = Eigen::Vector3d(x(rng), y(rng), z(rng));
  size_t i = 0;
  Eigen::Vector3d gradient;
  for (auto _ : state) {
    benchmark::DoNotOptimize(snapshot->Distance(points[i], &gradient));
    benchmark::DoNotOptimize(gradient);
    i = (i + 1) & 4095;
  }
}
BENCHMARK_CAPTURE(BM_DistanceQuery, 2d, MapLayout::k2d);
BENCHMARK_CAPTURE(BM_DistanceQuery, 3d, MapLayout::k3d);

}  // namespace
}  // namespace warmstart::mapping

BENCHMARK_MAIN();
