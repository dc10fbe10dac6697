#include "mapping/occupancy_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <random>
#include <thread>

#include "common/error.h"
#include "tests/mapping/synthetic_depth.h"

namespace warmstart::mapping {
namespace {

using testing::Box;
using testing::CameraPose;
using testing::D435Intrinsics;
using testing::RenderBoxes;

// A wall 0.2 m thick whose camera-facing side is x = 4.05 (the middle of a cell column, so the
// returns land well inside the cells [4.0, 4.1)), spanning y in [-2, 2], z in [0, 4].
const Box kWall{Eigen::Vector3d(4.05, -2.0, 0.0), Eigen::Vector3d(4.25, 2.0, 4.0)};

class OccupancyMapTest : public ::testing::TestWithParam<MapLayout> {
 protected:
  MappingConfig Config() const {
    MappingConfig c;
    c.layout = GetParam();
    return c;
  }
  static Eigen::Vector3d P(double x, double y) { return {x, y, 2.05}; }
  static void Integrate(OccupancyMap* map, const Eigen::Isometry3d& pose,
                        const std::vector<Box>& boxes) {
    map->Integrate(RenderBoxes(D435Intrinsics(), pose, boxes), pose);
  }
};

TEST_P(OccupancyMapTest, SingleWallMarksWallOccupiedFrontFreeBehindUnknown) {
  OccupancyMap map(Config());
  const Eigen::Isometry3d pose = CameraPose(Eigen::Vector3d(0, 0, 2), 0.0);
  const IntegrationStats stats = map.Integrate(RenderBoxes(D435Intrinsics(), pose, {kWall}), pose);
  EXPECT_EQ(stats.rays, 320 * 240);
  EXPECT_GT(stats.rays_traced, 0);
  EXPECT_LT(stats.rays_traced, stats.rays);
  const auto snap = map.Snapshot();
  EXPECT_EQ(snap->frames_integrated(), 1);
  // The wall.
  for (double y : {-1.5, -0.35, 0.05, 1.25}) EXPECT_EQ(snap->At(P(4.05, y)), Occupancy::kOccupied);
  // In front of it.
  for (const Eigen::Vector3d& p : {P(0.55, 0.05), P(2.0, -0.4), P(3.55, 0.95), P(3.95, 0.05)}) {
    EXPECT_EQ(snap->At(p), Occupancy::kFree) << p.transpose();
  }
  // Behind it, and outside the field of view.
  for (const Eigen::Vector3d& p :
       {P(4.15, 0.05), P(5.0, 0.05), P(7.0, 0.5), P(2.0, 8.0), P(-1.0, 0.05)}) {
    EXPECT_EQ(snap->At(p), Occupancy::kUnknown) << p.transpose();
  }
  // Only the wall's first cell column is occupied.
  const GridGeometry& g = snap->geometry();
  int64_t occupied = 0;
  for (int64_t i = 0; i < g.num_cells(); ++i) {
    if (snap->StateAtCell(i) != Occupancy::kOccupied) continue;
    ++occupied;
    EXPECT_EQ(g.CellOfIndex(i).x(), 90) << g.CellOfIndex(i).transpose();
  }
  EXPECT_GT(occupied, 0);
  // Distance at a cell centre 1 m in front of the wall, gradient pointing away from it.
  Eigen::Vector3d gradient;
  EXPECT_NEAR(snap->Distance(P(3.05, 0.05), &gradient), 1.0, 1e-5);
  EXPECT_NEAR(map.Distance(P(3.05, 0.05), nullptr), 1.0, 1e-5);
  EXPECT_LT(snap->Distance(P(3.1, 0.05), nullptr), 1.0);
  EXPECT_EQ(map.At(P(4.05, 0.05)), Occupancy::kOccupied);
  EXPECT_LT(snap->Distance(P(4.05, 0.05), nullptr), 0.0);
}

TEST_P(OccupancyMapTest, SecondViewFromTheOtherSideFillsMore) {
  OccupancyMap map(Config());
  Integrate(&map, CameraPose(Eigen::Vector3d(0, 0, 2), 0.0), {kWall});
  EXPECT_EQ(map.At(P(5.0, 0.05)), Occupancy::kUnknown);
  Integrate(&map, CameraPose(Eigen::Vector3d(8, 0, 2), M_PI), {kWall});
  EXPECT_EQ(map.At(P(4.05, 0.05)), Occupancy::kOccupied);  // the first side stays
  EXPECT_EQ(map.At(P(4.25, 0.05)), Occupancy::kOccupied);  // the far side [4.2, 4.3)
  EXPECT_EQ(map.At(P(4.15, 0.05)), Occupancy::kUnknown);   // inside the wall: never seen
  EXPECT_EQ(map.At(P(5.0, 0.05)), Occupancy::kFree);
  EXPECT_EQ(map.At(P(7.5, -0.5)), Occupancy::kFree);
  EXPECT_EQ(map.Snapshot()->frames_integrated(), 2);
}

TEST_P(OccupancyMapTest, RepeatedIntegrationOfTheSameViewIsStable) {
  OccupancyMap map(Config());
  const Eigen::Isometry3d pose = CameraPose(Eigen::Vector3d(0, 0.3, 2), 0.1);
  const DepthImage image = RenderBoxes(D435Intrinsics(), pose, {kWall});
  map.Integrate(image, pose);
  const auto first = map.Snapshot();
  for (int n = 0; n < 8; ++n) {
    const IntegrationStats stats = map.Integrate(image, pose);
    EXPECT_EQ(stats.cells_changed, 0);
    EXPECT_TRUE(stats.esdf_region.empty());
  }
  const auto last = map.Snapshot();
  EXPECT_EQ(first->states(), last->states());
  EXPECT_EQ(first->distances_m(), last->distances_m());
  const int64_t wall_cell = map.geometry().Index(map.geometry().CellOf(P(4.05, 0.35)));
  EXPECT_FLOAT_EQ(map.LogOddsAtCell(wall_cell), map.config().max_log_odds);
  // One misfire (a frame without any return) does not erase the wall.
  DepthImage blind = image;
  std::fill(blind.depth_m.begin(), blind.depth_m.end(), DepthImage::kNoReturn);
  map.Integrate(blind, pose);
  EXPECT_EQ(map.At(P(4.05, 0.35)), Occupancy::kOccupied);
  EXPECT_LT(map.LogOddsAtCell(wall_cell), map.config().max_log_odds);
}

TEST_P(OccupancyMapTest, ReturnsBeyondRangeClearUpToRangeOnly) {
  OccupancyMap map(Config());
  const Box far_wall{Eigen::Vector3d(8.05, -2, 0), Eigen::Vector3d(8.25, 2, 4)};
  Integrate(&map, CameraPose(Eigen::Vector3d(0, 0, 2), 0.0), {far_wall});
  EXPECT_EQ(map.At(P(5.85, 0.05)), Occupancy::kFree);
  EXPECT_EQ(map.At(P(6.25, 0.05)), Occupancy::kUnknown);
  EXPECT_EQ(map.At(P(8.05, 0.05)), Occupancy::kUnknown);
  for (uint8_t s : map.Snapshot()->states()) EXPECT_NE(s, uint8_t(Occupancy::kOccupied));
}

TEST_P(OccupancyMapTest, UnknownPoliciesGiveTheDocumentedDistances) {
  const Eigen::Vector3d behind_wall = P(4.85, 0.05);     // unseen, inside the frustum
  const Eigen::Vector3d behind_camera = P(-3.05, 0.05);  // unseen, outside the frustum
  const Eigen::Isometry3d pose = CameraPose(Eigen::Vector3d(0, 0, 2), 0.0);
  std::map<UnknownPolicy, std::shared_ptr<const EsdfSnapshot>> snaps;
  for (UnknownPolicy policy :
       {UnknownPolicy::kFree, UnknownPolicy::kOccupied, UnknownPolicy::kOptimisticWithinView}) {
    MappingConfig c = Config();
    c.unknown_policy = policy;
    OccupancyMap map(c);
    EXPECT_EQ(map.unknown_policy_name(), UnknownPolicyName(policy));
    Integrate(&map, pose, {kWall});
    snaps[policy] = map.Snapshot();
    EXPECT_EQ(snaps[policy]->unknown_policy(), policy);
    EXPECT_EQ(map.At(behind_wall), Occupancy::kUnknown);
    EXPECT_EQ(map.At(behind_camera), Occupancy::kUnknown);
    if (policy == UnknownPolicy::kOptimisticWithinView) {
      // Turn around: the cell behind the wall leaves the view, the other one enters it.
      Integrate(&map, CameraPose(Eigen::Vector3d(0, 0, 2), M_PI), {kWall});
      EXPECT_LT(map.Distance(behind_wall, nullptr), 0.0);
      EXPECT_EQ(map.At(behind_camera), Occupancy::kFree);  // now observed
      EXPECT_GT(map.Distance(behind_camera, nullptr), 0.0);
    }
  }
  const double cap = Config().esdf_max_distance_m;
  // free: unknown is not an obstacle: the distance to the wall, or the cap far from it.
  EXPECT_NEAR(snaps[UnknownPolicy::kFree]->Distance(behind_wall, nullptr), 0.8, 1e-5);
  EXPECT_NEAR(snaps[UnknownPolicy::kFree]->Distance(behind_camera, nullptr), cap, 1e-6);
  // occupied: unknown is an obstacle: minus the distance to the nearest free cell (3.95).
  EXPECT_NEAR(snaps[UnknownPolicy::kOccupied]->Distance(behind_wall, nullptr), -0.9, 1e-5);
  EXPECT_NEAR(snaps[UnknownPolicy::kOccupied]->Distance(behind_camera, nullptr), -cap, 1e-6);
  // optimistic-within-view: free inside the frustum, obstacle outside.
  EXPECT_NEAR(snaps[UnknownPolicy::kOptimisticWithinView]->Distance(behind_wall, nullptr), 0.8,
              1e-5);
  EXPECT_NEAR(snaps[UnknownPolicy::kOptimisticWithinView]->Distance(behind_camera, nullptr), -cap,
              1e-6);
  // Before any frame: everything unknown.
  MappingConfig c = Config();
  c.unknown_policy = UnknownPolicy::kOccupied;
  EXPECT_NEAR(OccupancyMap(c).Distance(P(1, 1), nullptr), -cap, 1e-6);
  c.unknown_policy = UnknownPolicy::kFree;
  EXPECT_NEAR(OccupancyMap(c).Distance(P(1, 1), nullptr), cap, 1e-6);
}

TEST_P(OccupancyMapTest, ReadersNeverSeeATornMap) {
  MappingConfig c = Config();
  c.bounds_min_m = Eigen::Vector3d(-1, -3, 0);
  c.bounds_max_m = Eigen::Vector3d(5, 3, GetParam() == MapLayout::k2d ? 4 : 2.5);
  c.pixel_stride = 4;
  c.esdf_max_distance_m = 1.0;
  c.unknown_policy = UnknownPolicy::kOptimisticWithinView;
  OccupancyMap map(c);
  std::atomic<bool> done{false};
  std::atomic<int> verified{0};
  auto reader = [&](uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(-2, 6), y(-4, 4), z(0, 3);
    int64_t last_frame = 0;
    while (!done.load()) {
      const std::shared_ptr<const EsdfSnapshot> s = map.Snapshot();
      ASSERT_GE(s->frames_integrated(), last_frame);
      last_frame = s->frames_integrated();
      const std::vector<float> held = s->distances_m();
      // A complete snapshot: its distances are the transform of its own obstacle mask.
      const EsdfMap recomputed(s->geometry(), s->states(), s->obstacle(), s->options());
      ASSERT_EQ(recomputed.distances_m(), held) << "frame " << s->frames_integrated();
      for (int n = 0; n < 1000; ++n) {
        Eigen::Vector3d gradient;
        ASSERT_TRUE(
            std::isfinite(map.Distance(Eigen::Vector3d(x(rng), y(rng), z(rng)), &gradient)));
      }
      ASSERT_EQ(s->distances_m(), held);  // unchanged while held
      ++verified;
    }
  };
  std::vector<std::thread> readers;
  for (uint32_t i = 0; i < 3; ++i) readers.emplace_back(reader, i + 1);
  for (int frame = 0; frame < 40; ++frame) {
    const double wall_x = 1.05 + 0.1 * (frame % 7) * 3;
    const Box wall{Eigen::Vector3d(wall_x, -1.0 + 0.1 * (frame % 5), 0.0),
                   Eigen::Vector3d(wall_x + 0.3, 1.5, 4.0)};
    const Eigen::Isometry3d pose =
        CameraPose(Eigen::Vector3d(0, 0.2 * (frame % 3), 2), 0.3 * ((frame % 4) - 1.5));
    Integrate(&map, pose, {wall});
  }
  done = true;
  for (auto& t : readers) t.join();
  EXPECT_GT(verified.load(), 0);
  EXPECT_EQ(map.Snapshot()->frames_integrated(), 40);
}

INSTANTIATE_TEST_SUITE_P(Layouts, OccupancyMapTest,
                         ::testing::Values(MapLayout::k2d, MapLayout::k3d), [](const auto& info) {
                           return info.param == MapLayout::k2d ? "Grid2d" : "Voxels3d";
                         });

TEST(OccupancyMap2dTest, OnlyReturnsInTheBandAreHits) {
  MappingConfig c;  // 2d, band [1.5, 2.5]
  OccupancyMap map(c);
  // A low box (top at 1.0 m) and a box floating above the band.
  const Box low{Eigen::Vector3d(3.05, -3, 0), Eigen::Vector3d(3.3, -1, 1.0)};
  const Box high{Eigen::Vector3d(3.05, 1, 3.0), Eigen::Vector3d(3.3, 3, 4.0)};
  const Box in_band{Eigen::Vector3d(3.05, -0.5, 1.8), Eigen::Vector3d(3.3, 0.5, 2.2)};
  const Eigen::Isometry3d pose = CameraPose(Eigen::Vector3d(0, 0, 2), 0.0);
  map.Integrate(RenderBoxes(D435Intrinsics(), pose, {low, high, in_band}), pose);
  EXPECT_EQ(map.At(Eigen::Vector3d(3.05, 0.05, 0)), Occupancy::kOccupied);
  EXPECT_NE(map.At(Eigen::Vector3d(3.05, -2.0, 0)), Occupancy::kOccupied);
  EXPECT_NE(map.At(Eigen::Vector3d(3.05, 2.0, 0)), Occupancy::kOccupied);
}

TEST(OccupancyMapConfigTest, RejectsAMalformedDepthImage) {
  OccupancyMap map{MappingConfig{}};
  DepthImage image;
  image.intrinsics = D435Intrinsics();
  image.depth_m.assign(10, 1.0f);
  try {
    map.Integrate(image, Eigen::Isometry3d::Identity());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("expected 640 x 480 pixels"));
  }
}

TEST(OccupancyMapConfigTest, RejectsInvalidConfig) {
  MappingConfig c;
  c.pixel_stride = 0;
  try {
    OccupancyMap map(c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pixel_stride: expected an integer >= 1, got 0"));
  }
}

}  // namespace
}  // namespace warmstart::mapping
