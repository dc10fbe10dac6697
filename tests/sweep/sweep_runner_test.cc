#include "benchmarks/sweep/sweep_runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"

namespace warmstart::sweep {
namespace {

SweepConfig Config() {
  return SweepConfigFromJson(nlohmann::json::parse(R"({
    "schema": "warmstart.sweep/1", "name": "t", "scenes": ["a", "b"], "world_seeds": [1, 2],
    "runs_per_cell": 3, "planners": ["p", "q"]})"), "s.json");
}

// A deterministic stand-in for a flight: depends only on the run's identity; one run throws.
nlohmann::json FakeFlight(const RunSpec& spec) {
  if (spec.scene.label == "b" && spec.world_seed == 2 && spec.run_index == 1 &&
      spec.planner.label == "q") {
    throw std::runtime_error("simulated crash");
  }
  return {{"schema", "warmstart.flight/1"},
          {"success", spec.run_seed % 3 != 0},
          {"trajectory_cost", static_cast<double>(spec.run_seed % 97)},
          {"wall_time_ms", 1.0}};
}

std::string OutDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" +
                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// key -> record without timing fields.
std::map<std::string, nlohmann::json> Records(const std::vector<std::string>& dirs) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& dir : dirs) {
    std::ifstream in(dir + "/runs.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      auto j = nlohmann::json::parse(line);
      j.erase("wall_time_ms");
      EXPECT_TRUE(out.emplace(j["key"].get<std::string>(), j).second) << "duplicate " << j["key"];
    }
  }
  return out;
}

TEST(SweepRunnerTest, RecordsEveryRunAndAFailureDoesNotStopTheSweep) {
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = OutDir("");
  const SweepSummary summary = RunSweep(Config(), options, FakeFlight, progress);
  EXPECT_EQ(summary.total, 24);
  EXPECT_EQ(summary.ran, 24);
  EXPECT_EQ(summary.errors, 1);
  const auto records = Records({options.out_dir});
  ASSERT_EQ(records.size(), 24u);
  int errors = 0;
  for (const auto& [key, r] : records) {
    if (r.value("failure_reason", "") == "error") {
      ++errors;
      EXPECT_EQ(r["error"], "simulated crash");
    }
    EXPECT_TRUE(r.contains("scene") && r.contains("run_seed") && r.contains("planner"));
  }
  EXPECT_EQ(errors, 1);
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/sweep.json"));
  EXPECT_THAT(progress.str(), ::testing::HasSubstr("[24/24]"));
}

TEST(SweepRunnerTest, JobsDoNotChangeResults) {
  std::ostringstream progress;
  SweepOptions one, two;
  one.out_dir = OutDir("1");
  two.out_dir = OutDir("2");
  two.jobs = 2;
  RunSweep(Config(), one, FakeFlight, progress);
  RunSweep(Config(), two, FakeFlight, progress);
  EXPECT_EQ(Records({one.out_dir}), Records({two.out_dir}));
}

TEST(SweepRunnerTest, ShardsTogetherEqualTheWhole) {
  std::ostringstream progress;
  SweepOptions whole;
  whole.out_dir = OutDir("whole");
  RunSweep(Config(), whole, FakeFlight, progress);
  std::vector<std::string> shard_dirs;
  int total = 0;
  for (int k = 1; k <= 3; ++k) {
    SweepOptions shard;
    shard.out_dir = OutDir("shard" + std::to_string(k));
    shard.shard_index = k;
    shard.shard_count = 3;
    total += RunSweep(Config(), shard, FakeFlight, progress).total;
    shard_dirs.push_back(shard.out_dir);
  }
  EXPECT_EQ(total, 24);
  EXPECT_EQ(Records(shard_dirs), Records({whole.out_dir}));
}

TEST(SweepRunnerTest, ResumeAfterATornWriteNeitherLosesNorRepeats) {
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = OutDir("");
  // An interrupted sweep: 5 whole records, then half a line.
  int calls = 0;
  try {
    RunSweep(Config(), options, [&](const RunSpec& spec) {
      if (++calls > 5) throw std::logic_error("stop");
      return FakeFlight(spec);
    }, progress);
  } catch (...) {
  }
  // Keep the first 5 lines and tear the 6th.
  std::ifstream in(options.out_dir + "/runs.jsonl");
  std::string text, line;
  for (int i = 0; i < 5 && std::getline(in, line); ++i) text += line + "\n";
  in.close();
  std::ofstream(options.out_dir + "/runs.jsonl") << text << R"({"schema":"warmstart.fli)";

  EXPECT_THROW(RunSweep(Config(), options, FakeFlight, progress), InputError);  // no --resume
  options.resume = true;
  const SweepSummary resumed = RunSweep(Config(), options, FakeFlight, progress);
  EXPECT_EQ(resumed.skipped, 5);
  EXPECT_EQ(resumed.ran, 19);
  SweepOptions reference;
  reference.out_dir = OutDir("reference");
  RunSweep(Config(), reference, FakeFlight, progress);
  EXPECT_EQ(Records({options.out_dir}), Records({reference.out_dir}));
}

// Runs recorded under another config hash (another config, or an older world generator, whose
// worlds differ) are an error on --resume, naming the file, the line and both hashes.
TEST(SweepRunnerTest, ResumeOnRunsOfAnotherConfigIsAnError) {
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = OutDir("");
  RunSweep(Config(), options, FakeFlight, progress);
  std::ifstream in(options.out_dir + "/runs.jsonl");
  std::string first;
  std::getline(in, first);
  in.close();
  nlohmann::json old = nlohmann::json::parse(first);
  old["config_hash"] = "0123456789abcdef";  // as written by an older generator's sweep
  std::ofstream(options.out_dir + "/runs.jsonl", std::ios::app) << old.dump() << "\n";
  options.resume = true;
  try {
    RunSweep(Config(), options, FakeFlight, progress);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("runs.jsonl:25: recorded with config hash "
                                               "0123456789abcdef"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(ConfigHash(Config())));
  }
}

// A corrupt complete line in the middle of runs.jsonl: --resume refuses, naming the line, and
// touches nothing.
TEST(SweepRunnerTest, ResumeOnACorruptMiddleLineIsAnErrorAndChangesNothing) {
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = OutDir("");
  RunSweep(Config(), options, FakeFlight, progress);
  const std::string path = options.out_dir + "/runs.jsonl";
  std::vector<std::string> lines;
  {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  lines[2] = lines[2].substr(0, lines[2].size() / 2) + "#garbage#";
  {
    std::ofstream out(path);
    for (const auto& line : lines) out << line << "\n";
  }
  const auto before = std::filesystem::file_size(path);
  options.resume = true;
  try {
    RunSweep(Config(), options, FakeFlight, progress);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("runs.jsonl:3: not a JSON record"));
  }
  EXPECT_EQ(std::filesystem::file_size(path), before);
}

// A tmpfs of `size` at `dir` (root only; the caller skips when it cannot be mounted).
bool MountTmpfs(const std::string& dir, const std::string& size, std::string* why) {
  std::filesystem::create_directories(dir);
  if (mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) {
    *why = std::strerror(errno);
    return false;
  }
  return true;
}

// Records of about 1 KB, so that a small disk fills after a few.
nlohmann::json BulkyFlight(const RunSpec& spec) {
  nlohmann::json record = FakeFlight(spec);
  record["padding"] = std::string(1000, 'x');
  return record;
}

nlohmann::json NoThrow(const RunSpec& spec) {
  try {
    return BulkyFlight(spec);
  } catch (const std::exception&) {
    return {{"schema", "warmstart.flight/1"},
            {"success", false},
            {"failure_reason", "error"},
            {"error", "simulated crash"}};
  }
}

TEST(SweepRunnerFaultTest, AFullDiskIsAClearErrorAndKeepsTheWholeRecords) {
  const std::string mount_point = OutDir("-disk");
  std::string why;
  if (!MountTmpfs(mount_point, "8k", &why)) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << why << "): full-disk test skipped";
  }
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = mount_point + "/out";
  options.jobs = 2;
  std::string error;
  try {
    RunSweep(Config(), options, NoThrow, progress);
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_THAT(error, ::testing::HasSubstr("runs.jsonl: cannot append a run record (No space left"));
  // Every line on the full disk is a whole record; moved to a disk with room, --resume
  // completes the sweep with the records of an uninterrupted one.
  const std::string moved = OutDir("-moved");
  std::filesystem::copy(options.out_dir, moved);
  umount2(mount_point.c_str(), MNT_DETACH);
  const auto partial = Records({moved});
  EXPECT_GT(partial.size(), 0u);
  EXPECT_LT(partial.size(), 24u);
  options.out_dir = moved;
  options.resume = true;
  RunSweep(Config(), options, NoThrow, progress);
  SweepOptions reference;
  reference.out_dir = OutDir("-reference");
  RunSweep(Config(), reference, NoThrow, progress);
  EXPECT_EQ(Records({moved}), Records({reference.out_dir}));
}

TEST(SweepRunnerFaultTest, AReadOnlyOutputDirectoryIsAClearErrorAndChangesNothing) {
  const std::string mount_point = OutDir("-ro");
  std::string why;
  if (!MountTmpfs(mount_point, "1m", &why)) {
    GTEST_SKIP() << "cannot mount a tmpfs here (" << why << "): read-only test skipped";
  }
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = mount_point + "/out";
  int calls = 0;
  try {
    RunSweep(
        Config(), options,
        [&](const RunSpec& spec) {
          if (++calls > 5) throw std::logic_error("stop");
          return FakeFlight(spec);
        },
        progress);
  } catch (...) {
  }
  const auto before = Records({options.out_dir});
  ASSERT_EQ(mount("tmpfs", mount_point.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr), 0)
      << std::strerror(errno);
  options.resume = true;
  std::string error;
  try {
    RunSweep(Config(), options, FakeFlight, progress);
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_THAT(error, ::testing::HasSubstr("Read-only file system"));
  EXPECT_EQ(Records({options.out_dir}), before);
  umount2(mount_point.c_str(), MNT_DETACH);
}

TEST(SweepRunnerTest, BadShardIsAnError) {
  std::ostringstream progress;
  SweepOptions options;
  options.out_dir = OutDir("");
  options.shard_index = 4;
  options.shard_count = 3;
  EXPECT_THROW(RunSweep(Config(), options, FakeFlight, progress), InputError);
}

}  // namespace
}  // namespace warmstart::sweep
