#include "benchmarks/expert_data/recorder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace warmstart::learning {
namespace {

ExpertOutcome Solved(double shift) {
  ExpertOutcome outcome;
  outcome.solved = true;
  outcome.solution.waypoints.resize(2, 2);
  outcome.solution.waypoints << 1 + shift, 2 + shift, 0, 0;
  outcome.solution.durations_s = Eigen::Vector3d(1, 1, 1);
  return outcome;
}

TEST(DatasetRecorderTest, KeepsGoodReplansAndCountsEveryDropByReason) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("warmstart-recorder-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  DatasetMeta meta;
  meta.depth.width_px = 4;
  meta.depth.height_px = 3;
  {
    DatasetWriter writer(dir.string(), meta);
    DatasetRecorder recorder(&writer, meta.depth);
    Observation obs;
    obs.start.position = Eigen::Vector3d(0, 0, 2);

    recorder.BeginFlight(101);
    const ReplanHook hook = recorder.Hook();
    hook(obs, Solved(0));
    ExpertOutcome failed;
    hook(obs, failed);
    ExpertOutcome collided = Solved(0.5);
    collided.collided = true;
    hook(obs, collided);
    hook(obs, Solved(1));
    recorder.EndFlight(false);

    recorder.BeginFlight(102);
    recorder.OnReplan(obs, Solved(0));
    recorder.OnReplan(obs, Solved(0));
    recorder.EndFlight(true);  // crashed: both samples dropped
    EXPECT_EQ(recorder.seeds(), (std::vector<uint64_t>{101, 102}));
    EXPECT_THROW(recorder.OnReplan(obs, Solved(0)), std::logic_error);
    writer.Finish();
  }
  const DatasetReader reader(dir.string());
  EXPECT_EQ(reader.sample_count(), 2);
  EXPECT_EQ(reader.dropped().at("expert_failed"), 1);
  EXPECT_EQ(reader.dropped().at("collision"), 1);
  EXPECT_EQ(reader.dropped().at("flight_crashed"), 2);
  const auto samples = reader.ReadAll();
  EXPECT_EQ(samples[0].replan_index, 0u);
  EXPECT_EQ(samples[1].replan_index, 3u);
  EXPECT_FLOAT_EQ(samples[1].waypoints_body_m[0], 2.0f);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace warmstart::learning
