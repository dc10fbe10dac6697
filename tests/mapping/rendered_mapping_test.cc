// The online map against rendered worlds: depth images from sensors::DepthCamera of true
// geometry, integrated through sensors::RenderAndIntegrate, checked against worlds/ distances.
// (The mapping library never includes worlds/; this test does, to judge it.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "common/math_constants.h"
#include "mapping/esdf.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "worlds/collision_world.h"
#include "worlds/scene_generator.h"
#include "worlds/world.h"

namespace warmstart::mapping {
namespace {

// One wall 0.2 m thick whose camera-facing side is x = 4.05 (mid-cell), y in [-2, 2], z [0, 4].
worlds::World WallWorld() {
  worlds::World world;
  world.name = "wall";
  world.bounds = {Eigen::Vector3d(-5, -12, 0), Eigen::Vector3d(35, 12, 4)};
  worlds::BoxObstacle wall;
  wall.center = Eigen::Vector3d(4.15, 0, 2);
  wall.size = Eigen::Vector3d(0.2, 4, 4);
  world.obstacles.push_back(wall);
  return world;
}

Eigen::Vector3d P(double x, double y) { return {x, y, 2.05}; }

class RenderedWallTest : public ::testing::TestWithParam<MapLayout> {
 protected:
  MappingConfig Config() const {
    MappingConfig c;
    c.layout = GetParam();
    return c;
  }
  const worlds::World world_ = WallWorld();
  const sensors::DepthCamera camera_{world_};
};

TEST_P(RenderedWallTest, OneViewMarksTheWallOccupiedFrontFreeBehindUnknown) {
  OccupancyMap map(Config());
  const auto view = sensors::RenderAndIntegrate(
      camera_, sensors::PoseFromYaw(Eigen::Vector3d(0, 0, 2), 0.0), 0.0, &map);
  EXPECT_GT(view.stats.rays, 0);
  EXPECT_EQ(view.depth.width(), 640);
  const auto snap = map.Snapshot();
  for (double y : {-1.55, -0.35, 0.05, 1.25}) {
    EXPECT_EQ(snap->At(P(4.05, y)), Occupancy::kOccupied) << y;
  }
  for (const Eigen::Vector3d& p : {P(0.55, 0.05), P(2.0, -0.4), P(3.55, 0.95), P(3.95, 0.05)}) {
    EXPECT_EQ(snap->At(p), Occupancy::kFree) << p.transpose();
  }
  for (const Eigen::Vector3d& p :
       {P(4.15, 0.05), P(5.0, 0.05), P(7.0, 0.5), P(2.0, 8.0), P(-1.0, 0.05)}) {
    EXPECT_EQ(snap->At(p), Occupancy::kUnknown) << p.transpose();
  }
  // Nothing but the wall's front cell column is occupied.
  const GridGeometry& g = snap->geometry();
  int64_t occupied = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    if (snap->StateAtCell(i) != Occupancy::kOccupied) continue;
    ++occupied;
    EXPECT_EQ(g.CellOfIndex(i).x(), 90) << g.CellOfIndex(i).transpose();
  }
  EXPECT_GT(occupied, 30);
  EXPECT_NEAR(snap->Distance(P(3.05, 0.05), nullptr), 1.0, 1e-5);
}

TEST_P(RenderedWallTest, ASecondViewFromTheOtherSideFillsMore) {
  OccupancyMap map(Config());
  sensors::RenderAndIntegrate(camera_, sensors::PoseFromYaw(Eigen::Vector3d(0, 0, 2), 0.0), 0.0,
                              &map);
  const CellCounts before = CountCells(*map.Snapshot());
  EXPECT_EQ(map.At(P(5.0, 0.05)), Occupancy::kUnknown);
  EXPECT_EQ(map.At(P(4.25, 0.05)), Occupancy::kUnknown);
  sensors::RenderAndIntegrate(camera_, sensors::PoseFromYaw(Eigen::Vector3d(8, 0, 2), kPi), 0.1,
                              &map);
  const CellCounts after = CountCells(*map.Snapshot());
  EXPECT_EQ(map.At(P(4.05, 0.05)), Occupancy::kOccupied);  // the first side stays
  EXPECT_EQ(map.At(P(4.25, 0.05)), Occupancy::kOccupied);  // the far side, cells [4.2, 4.3)
  EXPECT_EQ(map.At(P(4.15, 0.05)), Occupancy::kUnknown);   // the wall's inside: never seen
  EXPECT_EQ(map.At(P(5.0, 0.05)), Occupancy::kFree);
  EXPECT_EQ(map.At(P(7.5, -0.5)), Occupancy::kFree);
  EXPECT_GT(after.occupied, before.occupied);
  EXPECT_GT(after.free, before.free);
  EXPECT_LT(after.unknown, before.unknown);
}

TEST_P(RenderedWallTest, RepeatingTheSameViewChangesNothingAfterTheFirst) {
  OccupancyMap map(Config());
  const Eigen::Isometry3d pose = sensors::PoseFromYaw(Eigen::Vector3d(0, 0.3, 2), 0.1);
  const auto first_view = sensors::RenderAndIntegrate(camera_, pose, 0.0, &map);
  EXPECT_GT(first_view.stats.cells_changed, 0);
  const auto first = map.Snapshot();
  for (int n = 1; n <= 4; ++n) {
    const auto view = sensors::RenderAndIntegrate(camera_, pose, 0.0, &map);
    EXPECT_EQ(view.stats.cells_changed, 0) << n;
    EXPECT_TRUE(view.stats.esdf_region.empty()) << n;
  }
  const auto last = map.Snapshot();
  EXPECT_EQ(last->frames_integrated(), 5);
  EXPECT_EQ(first->states(), last->states());
  EXPECT_EQ(first->obstacle(), last->obstacle());
  EXPECT_EQ(first->distances_m(), last->distances_m());
}

TEST_P(RenderedWallTest, UnknownPoliciesGiveTheDocumentedAnswerAtUnseenCells) {
  const Eigen::Vector3d behind_wall = P(4.85, 0.05);     // unseen, inside the frustum
  const Eigen::Vector3d behind_camera = P(-3.05, 0.05);  // unseen, outside the frustum
  const double cap = Config().esdf_max_distance_m;
  for (UnknownPolicy policy :
       {UnknownPolicy::kFree, UnknownPolicy::kOccupied, UnknownPolicy::kOptimisticWithinView}) {
    MappingConfig c = Config();
    c.unknown_policy = policy;
    OccupancyMap map(c);
    sensors::RenderAndIntegrate(camera_, sensors::PoseFromYaw(Eigen::Vector3d(0, 0, 2), 0.0), 0.0,
                                &map);
    const auto snap = map.Snapshot();
    SCOPED_TRACE(std::string(UnknownPolicyName(policy)));
    // At() never depends on the policy.
    EXPECT_EQ(snap->At(behind_wall), Occupancy::kUnknown);
    EXPECT_EQ(snap->At(behind_camera), Occupancy::kUnknown);
    const double d_wall = snap->Distance(behind_wall, nullptr);
    const double d_camera = snap->Distance(behind_camera, nullptr);
    switch (policy) {
      case UnknownPolicy::kFree:  // unknown is free: distance to the wall's front cells (4.05)
        EXPECT_NEAR(d_wall, 0.8, 1e-5);
        EXPECT_NEAR(d_camera, cap, 1e-6);
        break;
      case UnknownPolicy::kOccupied:  // unknown is an obstacle: minus distance to free (3.95)
        EXPECT_NEAR(d_wall, -0.9, 1e-5);
        EXPECT_NEAR(d_camera, -cap, 1e-6);
        break;
      case UnknownPolicy::kOptimisticWithinView:  // free inside the last frustum only
        EXPECT_NEAR(d_wall, 0.8, 1e-5);
        EXPECT_NEAR(d_camera, -cap, 1e-6);
        break;
    }
    // Observed cells read the same under every policy.
    EXPECT_EQ(snap->At(P(2.0, 0.05)), Occupancy::kFree);
    EXPECT_GT(snap->Distance(P(2.0, 0.05), nullptr), 0.0);
    EXPECT_LT(snap->Distance(P(4.05, 0.05), nullptr), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, RenderedWallTest,
                         ::testing::Values(MapLayout::k2d, MapLayout::k3d),
                         [](const auto& info) { return std::string(MapLayoutName(info.param)); });

// Flying the poles scene (seed 8) along a straight line at 2 m, facing +x, a view every 0.1 s at
// 1 m/s: the map's obstacles are where the true ones are, and it finds almost all of the
// obstacle surface the camera could see.
class PolesFlightTest : public ::testing::Test {
 protected:
  static constexpr double kAltitudeM = 2.0;
  static constexpr double kLineYM = 1.0;  // clear of every pole of seed 8 (world generator 2)
  static constexpr double kRangeM = 6.0;

  static void SetUpTestSuite() {
    world_ = new worlds::World(worlds::GenerateScene("poles", 8));
    const sensors::DepthCamera camera(*world_);
    MappingConfig config;  // 2d, band [1.5, 2.5] around the 2 m altitude, 0.1 m cells
    map_ = new OccupancyMap(config);
    poses_ = new std::vector<Eigen::Vector3d>();
    half_fov_rad_ = 0.5 * camera.config().horizontal_fov_deg * kPi / 180.0;
    for (int k = 0; k <= 300; ++k) {  // x = 0 .. 30 m
      const Eigen::Vector3d p(0.1 * k, kLineYM, kAltitudeM);
      poses_->push_back(p);
      sensors::RenderAndIntegrate(camera, sensors::PoseFromYaw(p, 0.0), 0.1 * k, map_);
    }
  }
  static void TearDownTestSuite() {
    delete map_;
    delete poses_;
    delete world_;
  }

  static double TrueDistance(const Eigen::Vector2d& xy) {
    return worlds::SignedDistanceAtAltitude(*world_, xy, kAltitudeM);
  }
  // Whether the first obstacle surface point on the segment from the camera at `from` to the
  // centre of a true-obstacle cell (square of side `res` around `centre`) lies in that cell,
  // found by sphere tracing with the exact 2D distance.
  static bool Visible(const Eigen::Vector2d& from, const Eigen::Vector2d& centre, double res) {
    const Eigen::Vector2d d = centre - from;
    const double length = d.norm();
    double t = 0;
    for (int n = 0; n < 100000 && t < length; ++n) {
      const double distance = TrueDistance(from + d * (t / length));
      if (distance < 1e-7) break;
      t += distance;
    }
    const Eigen::Vector2d hit = from + d * (std::min(t, length) / length);
    return (hit - centre).cwiseAbs().maxCoeff() <= 0.5 * res;
  }
  // Inside the horizontal field of view (camera facing +x) and within range of a sampled pose,
  // and not occluded from it.
  static bool SeenFromAnyPose(const Eigen::Vector2d& centre, double res) {
    for (const Eigen::Vector3d& p : *poses_) {
      const Eigen::Vector2d from = p.head<2>();
      const Eigen::Vector2d d = centre - from;
      if (d.norm() > kRangeM || d.x() <= 0) continue;
      if (std::atan2(std::abs(d.y()), d.x()) > half_fov_rad_) continue;
      if (Visible(from, centre, res)) return true;
    }
    return false;
  }

  static worlds::World* world_;
  static OccupancyMap* map_;
  static std::vector<Eigen::Vector3d>* poses_;
  static double half_fov_rad_;
};
worlds::World* PolesFlightTest::world_ = nullptr;
OccupancyMap* PolesFlightTest::map_ = nullptr;
std::vector<Eigen::Vector3d>* PolesFlightTest::poses_ = nullptr;
double PolesFlightTest::half_fov_rad_ = 0;

TEST_F(PolesFlightTest, EveryOccupiedCellLiesOnATrueObstacleSurface) {
  const auto snap = map_->Snapshot();
  const GridGeometry& g = snap->geometry();
  const double diagonal_m = std::sqrt(2.0) * g.resolution_m;
  int64_t occupied = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    if (snap->StateAtCell(i) != Occupancy::kOccupied) continue;
    ++occupied;
    const Eigen::Vector3i c = g.CellOfIndex(i);
    const Eigen::Vector2d centre = g.CellCenter(c.x(), c.y(), c.z()).head<2>();
    EXPECT_LE(std::abs(TrueDistance(centre)), diagonal_m) << centre.transpose();
  }
  EXPECT_GT(occupied, 100);
}

TEST_F(PolesFlightTest, AlmostAllOfTheVisibleObstacleSurfaceIsOccupied) {
  const auto snap = map_->Snapshot();
  const GridGeometry& g = snap->geometry();
  const double res = g.resolution_m;
  auto true_obstacle = [&](int i, int j) {
    return TrueDistance(g.CellCenter(i, j, 0).head<2>()) <= 0;
  };
  int64_t facing = 0, found = 0;
  std::vector<Eigen::Vector2d> missed;
  for (int j = 1; j + 1 < g.size_cells.y(); ++j) {
    for (int i = 1; i + 1 < g.size_cells.x(); ++i) {
      if (!true_obstacle(i, j)) continue;
      if (true_obstacle(i - 1, j) && true_obstacle(i + 1, j) && true_obstacle(i, j - 1) &&
          true_obstacle(i, j + 1)) {
        continue;  // no free neighbour: not on the surface
      }
      const Eigen::Vector2d centre = g.CellCenter(i, j, 0).head<2>();
      if (!SeenFromAnyPose(centre, res)) continue;
      ++facing;
      if (snap->StateAtCell(g.Index(i, j, 0)) == Occupancy::kOccupied) {
        ++found;
      } else {
        missed.push_back(centre);
      }
    }
  }
  EXPECT_GT(facing, 60);
  const double fraction = facing > 0 ? static_cast<double>(found) / facing : 0.0;
  std::string first_missed;
  for (size_t k = 0; k < missed.size() && k < 10; ++k) {
    first_missed +=
        " (" + std::to_string(missed[k].x()) + ", " + std::to_string(missed[k].y()) + ")";
  }
  // Today 77 of 80: the misses are cells whose centre lies within 6 mm of a cylinder, mostly free
  // space that later grazing rays clear.
  EXPECT_GE(fraction, 0.95) << found << " of " << facing << "; missed e.g." << first_missed;
  std::printf("%lld of %lld visible surface cells occupied\n", static_cast<long long>(found),
              static_cast<long long>(facing));
  RecordProperty("facing_cells", static_cast<int>(facing));
  RecordProperty("found_cells", static_cast<int>(found));
}

// (Each test is its own process under ctest, so each flies the line once: keep them few.)
TEST_F(PolesFlightTest, TheLineIsCollisionFreeAndMappedFree) {
  const worlds::CollisionWorld collision(*world_);
  for (const Eigen::Vector3d& p : *poses_) EXPECT_GT(collision.Clearance(p), 0.1) << p.transpose();
  for (double x = 0.5; x <= 29.5; x += 0.5) {
    EXPECT_EQ(map_->At(Eigen::Vector3d(x, kLineYM, kAltitudeM)), Occupancy::kFree) << x;
  }
}

// A camera that traces only the map's TraceRegion (what a flight's map camera does) must give the
// same map as one that traces everything: every cell's log-odds and every frame's statistics,
// over poses all around the grid and the band, on its edges, tilted, and outside it.
struct RegionCase {
  const char* scene;
  MapLayout layout;
  double min_range_m;
};

class TraceRegionTest : public ::testing::TestWithParam<RegionCase> {};

std::vector<Eigen::Isometry3d> RegionPoses(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  const double edge_heights[] = {1.5,        2.5,        1.5 + 1e-5, 2.5 - 1e-5, 1.5 - 1e-5,
                                 1.5 + 1e-3, 2.5 - 1e-3, 0.2,        3.9};
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 48; ++k) {
    Eigen::Vector3d p(uniform(-6, 36), uniform(-13, 13), uniform(1.2, 2.8));
    if (k % 3 == 0) p.z() = edge_heights[(k / 3) % 9];
    Eigen::Isometry3d T = sensors::PoseFromYaw(p, uniform(-kPi, kPi));
    if (k % 2 == 1) {  // tilted, as a braking or turning drone is
      T.linear() = T.linear() * Eigen::AngleAxisd(uniform(-0.35, 0.35), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(uniform(-0.35, 0.35), Eigen::Vector3d::UnitX());
    }
    poses.push_back(T);
  }
  return poses;
}

TEST_P(TraceRegionTest, TheMapIsTheMapOfTheFullImage) {
  const RegionCase c = GetParam();
  const worlds::World world = worlds::GenerateScene(c.scene, 3);
  MappingConfig config;
  config.layout = c.layout;
  config.min_range_m = c.min_range_m;
  sensors::CameraConfig camera_config;  // a flight's map camera: the map's pixel grid
  camera_config.width_px = 320;
  camera_config.height_px = 240;
  const sensors::DepthCamera camera(world, camera_config);
  OccupancyMap full_map(config), region_map(config);
  const sensors::TraceRegion region = sensors::MapTraceRegion(region_map);

  int64_t cut_pixels = 0, frames = 0;
  for (const Eigen::Isometry3d& T : RegionPoses(7)) {
    const double stamp_s = 0.1 * frames++;
    const DepthImage full = camera.Render(T, stamp_s);
    const DepthImage cut = camera.Render(T, stamp_s, &region);
    for (size_t i = 0; i < full.depth_m.size(); ++i) {
      if (full.depth_m[i] == cut.depth_m[i]) continue;
      ASSERT_TRUE(std::isinf(cut.depth_m[i])) << "only returns may be dropped, pixel " << i;
      ++cut_pixels;
    }
    const Eigen::Isometry3d T_world_camera = sensors::CameraPoseInWorld(camera, T);
    const IntegrationStats a = full_map.Integrate(full, T_world_camera);
    const IntegrationStats b = region_map.Integrate(cut, T_world_camera);
    ASSERT_EQ(a.rays, b.rays) << "frame " << frames;
    ASSERT_EQ(a.rays_traced, b.rays_traced) << "frame " << frames;
    ASSERT_EQ(a.cells_updated, b.cells_updated) << "frame " << frames;
    ASSERT_EQ(a.cells_changed, b.cells_changed) << "frame " << frames;
  }
  const GridGeometry& g = full_map.geometry();
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    ASSERT_EQ(full_map.LogOddsAtCell(i), region_map.LogOddsAtCell(i)) << "cell " << i;
  }
  // The region did drop returns, so the comparison above tested something.
  EXPECT_GT(cut_pixels, 10000);
  std::printf("%lld returns beyond the region dropped in %lld frames\n",
              static_cast<long long>(cut_pixels), static_cast<long long>(frames));
}

TEST(TraceRegionNoiseTest, ANoisyCameraTracesEverything) {
  const worlds::World world = worlds::GenerateScene("poles", 3);
  sensors::CameraConfig camera_config;
  camera_config.width_px = 160;
  camera_config.height_px = 120;
  camera_config.noise_stddev_per_m2 = 0.01;
  const sensors::DepthCamera camera(world, camera_config);
  sensors::TraceRegion region;
  region.box = OccupancyMap(MappingConfig{}).RayBox();
  region.max_length_m = 1.0;
  for (const Eigen::Isometry3d& T : RegionPoses(11)) {
    EXPECT_EQ(camera.Render(T, 0.5).depth_m, camera.Render(T, 0.5, &region).depth_m);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, TraceRegionTest,
                         ::testing::Values(RegionCase{"poles", MapLayout::k2d, 0.05},
                                           RegionCase{"forest", MapLayout::k2d, 0.05},
                                           RegionCase{"bricks", MapLayout::k2d, 0.05},
                                           RegionCase{"random-9", MapLayout::k2d, 1.5},
                                           RegionCase{"poles", MapLayout::k3d, 0.05},
                                           RegionCase{"forest", MapLayout::k3d, 1.5}),
                         [](const ::testing::TestParamInfo<RegionCase>& info) {
                           std::string name = std::string(info.param.scene) + "_" +
                                              std::string(MapLayoutName(info.param.layout)) +
                                              (info.param.min_range_m > 1 ? "_far_min_range" : "");
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace warmstart::mapping
