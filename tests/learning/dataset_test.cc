#include "learning/dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <filesystem>
#include <fstream>
#include <functional>

#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::learning {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() / ("warmstart-dataset-test-" + std::to_string(::getpid()) +
                                         "-" + std::to_string(counter++));
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }
  fs::path path() const { return path_; }

 private:
  fs::path path_;
};

using testing::ErrorOf;

Eigen::Matrix3d Rotation(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Observation RotatedObservation(double yaw, double pitch, double roll) {
  Observation obs;
  obs.T_world_body.linear() = Rotation(yaw, pitch, roll);
  obs.T_world_body.translation() = Eigen::Vector3d(1, 2, 2);
  obs.body_velocity = Eigen::Vector3d(0.5, -0.1, 0.05);
  obs.start.position = Eigen::Vector3d(1.8, 2.3, 2.0);
  obs.start.velocity = Eigen::Vector3d(0.7, 0.2, 0);
  obs.target.position = Eigen::Vector3d(6.0, 3.0, 2.0);
  obs.target.velocity = Eigen::Vector3d(0.8, 0, 0);
  return obs;
}

DatasetMeta SmallMeta() {
  DatasetMeta meta;
  meta.depth.width_px = 8;
  meta.depth.height_px = 6;
  meta.samples_per_shard = 3;
  meta.scene = "poles";
  meta.seeds = {11, 12, 18446744073709551615ull};
  meta.expert_config = {{"offsets_m", {0.0, 0.6, -0.6}}};
  return meta;
}

DatasetSample SampleNumber(int i, const DatasetMeta& meta) {
  DatasetSample s;
  s.flight_index = i / 2;
  s.replan_index = i % 2;
  for (int k = 0; k < meta.depth_values(); ++k) s.depth_m.push_back(0.1f * k + i);
  for (int k = 0; k < kInertialSize; ++k) s.inertial[k] = -0.5f * k + i;
  for (int k = 0; k < meta.waypoint_values(); ++k) s.waypoints_body_m.push_back(1.0f + k + i);
  for (int k = 0; k < meta.piece_count; ++k) s.durations_s.push_back(0.5f + 0.25f * k);
  return s;
}

std::string WriteSmallDataset(const std::string& dir, int samples) {
  const DatasetMeta meta = SmallMeta();
  DatasetWriter writer(dir, meta);
  for (int i = 0; i < samples; ++i) EXPECT_TRUE(writer.Add(SampleNumber(i, meta)));
  writer.Drop(DropReason::kExpertFailed, 2);
  writer.Drop(DropReason::kCollision);
  writer.Finish();
  return (fs::path(dir) / "index.json").string();
}

// ---- depth -------------------------------------------------------------------------------

TEST(DownsampleDepthTest, BlockMinimumAndMeanOfMetricDepthWithNoReturnsAtMaxRange) {
  DepthImage image;
  image.intrinsics.width_px = 4;
  image.intrinsics.height_px = 2;
  image.depth_m = {1,
                   2,
                   3,
                   DepthImage::kNoReturn,  //
                   4,
                   9,
                   std::nanf(""),
                   -1};
  DepthInputConfig config;
  config.width_px = 2;
  config.height_px = 1;
  config.max_range_m = 6;
  config.reduction = "min";
  EXPECT_THAT(DownsampleDepth(&image, config), ::testing::ElementsAre(1.0f, 0.0f));
  config.reduction = "mean";
  // Block 1: 1, 2, 4, 9 -> 6 (clipped) = 13 / 4; block 2: 3, 6 (inf), 6 (NaN), 0 = 15 / 4.
  EXPECT_THAT(DownsampleDepth(&image, config), ::testing::ElementsAre(13.0f / 4, 15.0f / 4));
}

// The block minimum against the plain definition (clean each pixel, then take the minimum), on
// an image with every kind of value: the fast path takes the minimum of the raw depths first.
TEST(DownsampleDepthTest, TheMinimumIsTheMinimumOfTheCleanedPixelsBitForBit) {
  DepthImage image;
  image.intrinsics.width_px = 640;
  image.intrinsics.height_px = 480;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> depth(-0.5f, 8.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  image.depth_m.resize(640 * 480);
  for (float& d : image.depth_m) {
    const int k = kind(rng);
    d = k == 0 ? std::nanf("") : k == 1 ? DepthImage::kNoReturn : k == 2 ? -0.0f : depth(rng);
  }
  // Some blocks with no number at all, and one of -infinity.
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) image.at(x, y) = std::nanf("");
    for (int x = 10; x < 20; ++x) image.at(x, y) = DepthImage::kNoReturn;
    image.at(25, y) = -std::numeric_limits<float>::infinity();
  }
  const DepthInputConfig config;
  const float max_range = static_cast<float>(config.max_range_m);
  const auto out = DownsampleDepth(&image, config);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) {
      float expected = std::numeric_limits<float>::infinity();
      for (int y = 10 * v; y < 10 * v + 10; ++y) {
        for (int x = 10 * u; x < 10 * u + 10; ++x) {
          const float d = image.at(x, y);
          const float clean = !(d < max_range) ? max_range : d > 0.0f ? d : 0.0f;
          expected = std::min(expected, clean);
        }
      }
      const float got = out[static_cast<size_t>(v) * 64 + u];
      ASSERT_EQ(std::memcmp(&got, &expected, sizeof(float)), 0) << "block " << u << ", " << v;
    }
  }
  EXPECT_EQ(out[0], max_range);
  EXPECT_EQ(out[1], max_range);
  EXPECT_EQ(out[2], 0.0f);
}

TEST(DownsampleDepthTest, NoImageIsNothingSeen) {
  DepthInputConfig config;
  const auto out = DownsampleDepth(nullptr, config);
  ASSERT_EQ(out.size(), static_cast<size_t>(config.width_px * config.height_px));
  for (float d : out) EXPECT_EQ(d, static_cast<float>(config.max_range_m));
}

TEST(DownsampleDepthTest, TheDefault640x480BecomesTenByTenBlocks) {
  DepthImage image;
  image.depth_m.assign(640 * 480, 5.0f);
  image.at(637, 475) = 0.5f;  // one close pixel in the last block
  const auto out = DownsampleDepth(&image, DepthInputConfig{});
  ASSERT_EQ(out.size(), 64u * 48u);
  EXPECT_EQ(out.back(), 0.5f);
  EXPECT_EQ(out[out.size() - 2], 5.0f);
}

// ---- frames and the inertial vector ------------------------------------------------------

TEST(InertialVectorTest, LayoutIsBodyVelocityAttitudeStartTarget) {
  const Observation obs = RotatedObservation(0.7, 0.1, -0.05);
  const InertialVector24 x = InertialVector(obs);
  const Eigen::Matrix3d r = obs.T_world_body.linear();
  EXPECT_TRUE(x.segment<3>(0).isApprox(obs.body_velocity));
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) EXPECT_DOUBLE_EQ(x(3 + 3 * row + col), r(row, col));
  }
  EXPECT_TRUE(x.segment<3>(12).isZero());  // the frame's origin is the planning start
  EXPECT_TRUE(x.segment<3>(15).isApprox(r.transpose() * obs.start.velocity));
  EXPECT_TRUE(
      x.segment<3>(18).isApprox(r.transpose() * (obs.target.position - obs.start.position)));
  EXPECT_TRUE(x.segment<3>(21).isApprox(r.transpose() * obs.target.velocity));
}

TEST(InertialVectorTest, PureYawPutsTheTargetAheadOnTheBodyXAxis) {
  Observation obs;
  obs.T_world_body.linear() = Rotation(M_PI / 2, 0, 0);  // facing +y
  obs.start.position = Eigen::Vector3d(1, 1, 2);
  obs.target.position = Eigen::Vector3d(1, 4, 2);
  const InertialVector24 x = InertialVector(obs);
  EXPECT_TRUE(x.segment<3>(18).isApprox(Eigen::Vector3d(3, 0, 0), 1e-12));
}

TEST(BodyFrameTest, OriginAtThePlanningStartOrientedLikeTheDrone) {
  const Observation obs = RotatedObservation(0.3, 0, 0);
  const Eigen::Isometry3d frame = BodyFrameOfPlanningStart(obs);
  EXPECT_TRUE(frame.translation().isApprox(obs.start.position));
  EXPECT_TRUE(frame.linear().isApprox(obs.T_world_body.linear()));
}

TEST(FrameTransformTest, BodyPredictionsLandOnTheExpectedWorldPointsUnderYaw) {
  Observation obs;
  obs.T_world_body.linear() = Rotation(M_PI / 2, 0, 0);
  obs.start.position = Eigen::Vector3d(2, 3, 2);
  Eigen::MatrixXd body(2, 2);
  body << 1, 2,  //
      0, -1;     // (1, 0) ahead, (2, -1) ahead and to the right
  const Eigen::MatrixXd world = WaypointsToWorld(obs, body);
  Eigen::MatrixXd expected(2, 2);
  expected << 2, 3,  // facing +y, the drone's right is +x
      4, 5;
  EXPECT_TRUE(world.isApprox(expected, 1e-12)) << world;
}

TEST(FrameTransformTest, PlanarWaypointsStayOnTheStartAltitudePlaneForAnyAttitude) {
  for (const auto& rpy : {Eigen::Vector3d(0.4, 0.2, -0.1), Eigen::Vector3d(-2.5, -0.3, 0.25),
                          Eigen::Vector3d(3.0, 0.0, 0.4)}) {
    const Observation obs = RotatedObservation(rpy.x(), rpy.y(), rpy.z());
    Eigen::MatrixXd world(2, 2);
    world << 3.0, 4.5,  //
        2.0, 3.5;
    const Eigen::MatrixXd body = WaypointsToBody(obs, world);
    EXPECT_TRUE(WaypointsToWorld(obs, body).isApprox(world, 1e-12));
    // The body coordinates are those of the 3D point on the plane.
    const Eigen::Vector3d p(world(0, 1), world(1, 1), obs.start.position.z());
    const Eigen::Vector3d q = obs.T_world_body.linear().transpose() * (p - obs.start.position);
    EXPECT_TRUE(body.col(1).isApprox(q.head<2>(), 1e-12));
  }
}

TEST(FrameTransformTest, SpatialWaypointsRoundTripAndMatchTheRigidTransform) {
  const Observation obs = RotatedObservation(-1.2, 0.3, 0.2);
  Eigen::MatrixXd body(3, 2);
  body << 1, 2,  //
      0.5, -1,   //
      0.2, 0;
  const Eigen::MatrixXd world = WaypointsToWorld(obs, body);
  const Eigen::Vector3d expected = obs.start.position + obs.T_world_body.linear() * body.col(0);
  EXPECT_TRUE(world.col(0).isApprox(expected, 1e-12));
  EXPECT_TRUE(WaypointsToBody(obs, world).isApprox(body, 1e-12));
}

TEST(MakeSampleTest, ExpertSolutionInTheBodyFrameColumnMajor) {
  Observation obs;
  obs.T_world_body.linear() = Rotation(M_PI, 0, 0);  // facing -x
  obs.start.position = Eigen::Vector3d(5, 0, 2);
  InitialGuess expert;
  expert.waypoints.resize(2, 2);
  expert.waypoints << 4, 3,  //
      1, -1;
  expert.durations_s = Eigen::Vector3d(1.0, 1.5, 2.0);
  const DatasetSample s = MakeSample(obs, expert, DepthInputConfig{}, 4, 9);
  EXPECT_EQ(s.flight_index, 4u);
  EXPECT_EQ(s.replan_index, 9u);
  ASSERT_EQ(s.waypoints_body_m.size(), 4u);
  EXPECT_NEAR(s.waypoints_body_m[0], 1, 1e-6);   // q0.x: 1 m ahead
  EXPECT_NEAR(s.waypoints_body_m[1], -1, 1e-6);  // q0.y: world +y is body right
  EXPECT_NEAR(s.waypoints_body_m[2], 2, 1e-6);
  EXPECT_NEAR(s.waypoints_body_m[3], 1, 1e-6);
  EXPECT_THAT(s.durations_s, ::testing::ElementsAre(1.0f, 1.5f, 2.0f));
  EXPECT_EQ(s.depth_m.size(), 64u * 48u);
}

// A reflected world (y -> -y) seen by the reflected drone gives the mirrored sample.
TEST(MirrorSampleTest, EqualsTheSampleOfTheMirroredObservation) {
  const Eigen::Matrix3d d = Eigen::Vector3d(1, -1, 1).asDiagonal();
  DepthInputConfig depth;
  depth.width_px = 8;
  depth.height_px = 6;
  DepthImage image;
  image.intrinsics.width_px = 8;
  image.intrinsics.height_px = 6;
  image.intrinsics.fx_px = image.intrinsics.fy_px = 4;
  image.intrinsics.cx_px = 4;
  image.intrinsics.cy_px = 3;
  DepthImage flipped = image;
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 8; ++u) {
      image.depth_m.push_back(1.0f + 0.3f * u + 0.05f * v);
      flipped.depth_m.push_back(1.0f + 0.3f * (7 - u) + 0.05f * v);
    }
  }
  Observation obs = RotatedObservation(0.7, 0.1, -0.05);
  obs.depth = &image;
  Observation mirrored = obs;
  mirrored.depth = &flipped;
  mirrored.T_world_body.linear() = d * obs.T_world_body.linear() * d;
  mirrored.T_world_body.translation() = d * obs.T_world_body.translation();
  mirrored.body_velocity = d * obs.body_velocity;
  for (State* s : {&mirrored.start, &mirrored.target}) {
    s->position = d * s->position;
    s->velocity = d * s->velocity;
  }
  InitialGuess expert;
  expert.waypoints.resize(2, 2);
  expert.waypoints << 3.0, 4.5,  //
      2.9, 2.4;
  expert.durations_s = Eigen::Vector3d(1.0, 1.5, 2.0);
  InitialGuess expert_mirrored = expert;
  expert_mirrored.waypoints.row(1) *= -1;

  const DatasetSample expected = MakeSample(mirrored, expert_mirrored, depth);
  const DatasetSample original = MakeSample(obs, expert, depth);
  const DatasetSample got = MirrorSample(original, 8, 6, 2);
  for (int i = 0; i < kInertialSize; ++i) EXPECT_NEAR(got.inertial[i], expected.inertial[i], 1e-5) << i;
  ASSERT_EQ(got.waypoints_body_m.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got.waypoints_body_m[i], expected.waypoints_body_m[i], 1e-5) << i;
  EXPECT_EQ(got.depth_m, expected.depth_m);
  EXPECT_EQ(got.durations_s, original.durations_s);
  // Twice is the identity.
  const DatasetSample back = MirrorSample(got, 8, 6, 2);
  EXPECT_EQ(back.depth_m, original.depth_m);
  EXPECT_EQ(back.waypoints_body_m, original.waypoints_body_m);
  for (int i = 0; i < kInertialSize; ++i) EXPECT_EQ(back.inertial[i], original.inertial[i]);
}

// ---- writer and reader -------------------------------------------------------------------

TEST(DatasetTest, RoundTripAcrossShards) {
  TempDir dir;
  WriteSmallDataset(dir.str(), 7);
  const DatasetReader reader(dir.str());
  EXPECT_EQ(reader.sample_count(), 7);
  ASSERT_EQ(reader.shards().size(), 3u);  // 3 + 3 + 1
  EXPECT_EQ(reader.shards()[0].file, "shard-00000.bin");
  EXPECT_EQ(reader.shards()[2].samples, 1);
  EXPECT_EQ(reader.meta().scene, "poles");
  EXPECT_EQ(reader.meta().seeds.back(), 18446744073709551615ull);
  EXPECT_EQ(reader.meta().expert_config, SmallMeta().expert_config);
  EXPECT_EQ(reader.dropped().at("expert_failed"), 2);
  EXPECT_EQ(reader.dropped().at("collision"), 1);
  EXPECT_EQ(reader.dropped().at("non_finite"), 0);
  EXPECT_EQ(reader.index_hash().size(), 16u);
  const auto samples = reader.ReadAll();
  ASSERT_EQ(samples.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    const DatasetSample expected = SampleNumber(i, SmallMeta());
    EXPECT_EQ(samples[i].flight_index, expected.flight_index);
    EXPECT_EQ(samples[i].replan_index, expected.replan_index);
    EXPECT_EQ(samples[i].depth_m, expected.depth_m);
    EXPECT_EQ(samples[i].inertial, expected.inertial);
    EXPECT_EQ(samples[i].waypoints_body_m, expected.waypoints_body_m);
    EXPECT_EQ(samples[i].durations_s, expected.durations_s);
  }
}

TEST(DatasetTest, ShardsAreLittleEndianFloat32WithAHeader) {
  TempDir dir;
  WriteSmallDataset(dir.str(), 1);
  std::ifstream in(dir.path() / "shard-00000.bin", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(bytes.size(), 32u + 4u * (2 + 48 + 24 + 4 + 3));
  EXPECT_EQ(bytes.substr(0, 4), "WSDS");
  EXPECT_EQ(static_cast<unsigned char>(bytes[12]), 8);  // depth width
  // The first depth value (0.0f) after the header and the two indices; the second is 0.1f.
  float second;
  std::memcpy(&second, bytes.data() + 32 + 8 + 4, 4);
  EXPECT_EQ(second, 0.1f);
}

TEST(DatasetTest, NonFiniteAndMisshapenSamplesAreDroppedAndCounted) {
  TempDir dir;
  const DatasetMeta meta = SmallMeta();
  DatasetWriter writer(dir.str(), meta);
  DatasetSample bad = SampleNumber(0, meta);
  bad.durations_s[1] = std::nanf("");
  EXPECT_FALSE(writer.Add(bad));
  DatasetSample short_depth = SampleNumber(1, meta);
  short_depth.depth_m.pop_back();
  EXPECT_FALSE(writer.Add(short_depth));
  EXPECT_TRUE(writer.Add(SampleNumber(2, meta)));
  writer.Finish();
  const DatasetReader reader(dir.str());
  EXPECT_EQ(reader.sample_count(), 1);
  EXPECT_EQ(reader.dropped().at("non_finite"), 1);
  EXPECT_EQ(reader.dropped().at("bad_shape"), 1);
}

TEST(DatasetTest, AnEmptyDatasetIsValid) {
  TempDir dir;
  { DatasetWriter writer(dir.str(), SmallMeta()); }  // the destructor finishes
  const DatasetReader reader(dir.str());
  EXPECT_EQ(reader.sample_count(), 0);
  EXPECT_TRUE(reader.ReadAll().empty());
}

TEST(DatasetTest, RefusesToOverwriteADataset) {
  TempDir dir;
  WriteSmallDataset(dir.str(), 1);
  EXPECT_THAT(ErrorOf([&] { DatasetWriter writer(dir.str(), SmallMeta()); }),
              HasSubstr("index.json: a dataset already exists here"));
}

TEST(DatasetErrorTest, MissingIndexNamesTheFile) {
  TempDir dir;
  fs::create_directories(dir.path());
  EXPECT_THAT(ErrorOf([&] { DatasetReader reader(dir.str()); }),
              HasSubstr((dir.path() / "index.json").string() + ": no dataset index"));
}

void EditIndex(const fs::path& index, const std::function<void(nlohmann::json*)>& edit) {
  nlohmann::json j = ReadJsonFile(index.string());
  edit(&j);
  WriteJsonFile(index.string(), j);
}

TEST(DatasetErrorTest, BadIndexEntriesNameTheFileAndKey) {
  struct Case {
    std::function<void(nlohmann::json*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json* j) { (*j)["schema"] = "warmstart.dataset/2"; }, "schema"},
      {[](nlohmann::json* j) { (*j)["extra"] = 1; }, "extra"},
      {[](nlohmann::json* j) { (*j)["depth"]["width_px"] = 0; }, "depth.width_px"},
      {[](nlohmann::json* j) { (*j)["dimension"] = 4; }, "dimension: expected 2 or 3"},
      {[](nlohmann::json* j) { (*j)["sample_count"] = 9; }, "sample_count: expected the sum"},
      {[](nlohmann::json* j) { (*j)["dropped"]["lost"] = 1; }, "dropped.lost"},
      {[](nlohmann::json* j) { (*j)["shards"][0]["file"] = "../x.bin"; }, "shards[0].file"},
      {[](nlohmann::json* j) { (*j)["shards"][1]["file"] = "shard-00009.bin"; },
       "shard-00009.bin: shard listed in index.json is missing"},
  };
  for (const auto& c : cases) {
    TempDir dir;
    const std::string index = WriteSmallDataset(dir.str(), 4);
    EditIndex(index, c.edit);
    const std::string error = ErrorOf([&] { DatasetReader reader(dir.str()); });
    EXPECT_THAT(error, HasSubstr(c.message));
    EXPECT_THAT(error, HasSubstr(dir.str()));
  }
}

// Found by fuzz/dataset_fuzzer (fuzz/regressions/dataset/): a piece count near INT_MAX made
// waypoint_values(), dimension * (piece_count - 1), overflow an int (UBSan) before the checks.
TEST(DatasetErrorTest, AHugePieceCountIsAnErrorNotAnOverflow) {
  for (const int64_t piece_count : {int64_t{1073741825}, int64_t{1001}, int64_t{4294967299}}) {
    TempDir dir;
    const std::string index = WriteSmallDataset(dir.str(), 4);
    EditIndex(index, [&](nlohmann::json* j) { (*j)["piece_count"] = piece_count; });
    const std::string error = ErrorOf([&] { DatasetReader reader(dir.str()); });
    EXPECT_THAT(error, HasSubstr(index + ": piece_count: expected an integer in ["));
  }
}

TEST(DatasetErrorTest, CorruptShardsNameTheShard) {
  TempDir dir;
  WriteSmallDataset(dir.str(), 4);
  const fs::path shard = dir.path() / "shard-00000.bin";
  {
    // Flip one byte of a depth value: same size, wrong hash.
    std::fstream f(shard, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(50);
    f.put('\x7f');
  }
  const DatasetReader reader(dir.str());
  EXPECT_THAT(ErrorOf([&] { reader.ReadAll(); }), HasSubstr(shard.string() + ": content hash"));
  fs::resize_file(shard, 40);
  EXPECT_THAT(ErrorOf([&] { reader.ReadShard(0); }), HasSubstr(shard.string() + ": expected"));
  EXPECT_NO_THROW(reader.ReadShard(1));
}

TEST(DatasetErrorTest, AHeaderThatDisagreesWithTheIndexIsReported) {
  TempDir dir;
  const std::string index = WriteSmallDataset(dir.str(), 1);
  // Same byte count, header says 7 pieces: rewrite the hash so only the header check can fail.
  const fs::path shard = dir.path() / "shard-00000.bin";
  std::string bytes;
  {
    std::ifstream in(shard, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  bytes[28] = 7;
  {
    std::ofstream out(shard, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  EditIndex(index, [&](nlohmann::json* j) { (*j)["shards"][0]["fnv1a64"] = Fnv1a64Hex(bytes); });
  const DatasetReader reader(dir.str());
  EXPECT_THAT(ErrorOf([&] { reader.ReadAll(); }),
              HasSubstr(shard.string() + ": header duration values: expected 3"));
}

TEST(Fnv1aTest, KnownValues) {
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace warmstart::learning
