// End-to-end tests of the warmstart binary: exit codes, outputs, and the error messages users see.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/my_box_model.h"
#include "tests/support/run_cli.h"

namespace {

using ::testing::HasSubstr;

using warmstart::testing::RunCli;
using warmstart::testing::RunResult;
using warmstart::testing::kOnePoleProblem;

// Tests run in parallel processes: keep their files apart.
std::string TestPath(const std::string& name) {
  return ::testing::TempDir() + "/" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + "-" + name;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TestPath(name);
  std::ofstream(path) << text;
  return path;
}

TEST(CliSolveTest, SolvesAndPrintsTheSolveRecord) {
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const RunResult r = RunCli("solve --problem " + problem + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["schema"], "warmstart.solve/1");
  EXPECT_EQ(j["initializer"], "uniform");
  for (const char* key : {"status", "iterations", "evaluations", "init_time_ms", "opt_time_ms",
                          "total_time_ms", "cost", "initial_guess", "solution", "samples"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["samples"].size(), 10u);
  EXPECT_NEAR(j["samples"][1]["t"].get<double>(), 0.1, 1e-12);
  EXPECT_LT(j["cost"]["total"].get<double>(), j["initial_cost"]["total"].get<double>());
}

TEST(CliSolveTest, TheReferencePresetReportsWhyItStoppedAndCountsAsSciPy) {
  std::string text = kOnePoleProblem;
  const std::string from = R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})";
  text.replace(text.find(from), from.size(),
               R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]},
  "optimizer": {"preset": "reference"})");
  const std::string problem = WriteFile("reference.json", text);
  // One solve from the uniform guess stops early inside the pole (the reference's early stops)
  // and is rejected, as a flight's first attempt would be; the retry protocol recovers.
  const RunResult r = RunCli("solve --problem " + problem + " --json");
  ASSERT_NE(r.exit_code, 2) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["optimizer"]["preset"], "reference");
  EXPECT_EQ(j["optimizer"]["algorithm"], "scipy_lbfgsb");
  const std::string reason = j["stop_reason"];
  EXPECT_TRUE(reason == "gradient" || reason == "relative_cost" || reason == "line_search_failed")
      << reason;
  EXPECT_EQ(j["candidates"][0]["stop_reason"], reason);
  EXPECT_GE(j["iterations"].get<int>(), 0);
  // Without --retry and without a "retry" key a solve is a single solve.
  EXPECT_FALSE(j["retry"]["enabled"].get<bool>());
  EXPECT_EQ(j["attempts"].size(), 1u);
  EXPECT_EQ(j["attempts"][0]["stop_reason"], reason);
  const RunResult retried = RunCli("solve --problem " + problem + " --retry reference --json");
  ASSERT_EQ(retried.exit_code, 0) << retried.output;
  const auto k = nlohmann::json::parse(retried.output);
  EXPECT_EQ(k["retry"]["collision_cost_tol"], 5.0);
  EXPECT_GE(k["attempts"].size(), 1u);
  EXPECT_EQ(k["attempts"][k["kept_attempt"].get<int>()]["stop_reason"], k["stop_reason"]);
}

TEST(CliSolveTest, RetryPlansAsAFlightPlans) {
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const RunResult paper = RunCli("solve --problem " + problem + " --retry paper --json");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  const auto j = nlohmann::json::parse(paper.output);
  EXPECT_TRUE(j["retry"]["enabled"].get<bool>());
  EXPECT_EQ(j["retry"]["collision_cost_tol"], 10.0);
  EXPECT_GE(j["attempts"].size(), 1u);
  const RunResult reference = RunCli("solve --problem " + problem + " --retry reference --json");
  ASSERT_EQ(reference.exit_code, 0) << reference.output;
  EXPECT_EQ(nlohmann::json::parse(reference.output)["retry"]["collision_cost_tol"], 5.0);
  // A problem file's "retry" key, overridden by --retry.
  std::string text = kOnePoleProblem;
  const std::string from = R"("schema": "warmstart.problem/1",)";
  text.replace(text.find(from), from.size(), R"("schema": "warmstart.problem/1", "retry": "paper",)");
  const std::string with_key = WriteFile("retry.json", text);
  const auto keyed = nlohmann::json::parse(RunCli("solve --problem " + with_key + " --json").output);
  EXPECT_TRUE(keyed["retry"]["enabled"].get<bool>());
  const auto off =
      nlohmann::json::parse(RunCli("solve --problem " + with_key + " --retry off --json").output);
  EXPECT_FALSE(off["retry"]["enabled"].get<bool>());
  // Bad values name the file (or flag) and the key.
  text.replace(text.find(R"("retry": "paper")"), 16, R"("retry": "often")");
  const RunResult bad = RunCli("solve --problem " + WriteFile("bad-retry.json", text));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("bad-retry.json"));
  EXPECT_THAT(bad.output, HasSubstr("retry: expected \"paper\", \"reference\", \"off\""));
  const RunResult flag = RunCli("solve --problem " + problem + " --retry sometimes");
  EXPECT_NE(flag.exit_code, 0);
  EXPECT_THAT(flag.output, HasSubstr("--retry"));
}

TEST(CliSolveTest, EveryInitializerSolvesTheExampleProblem) {
  for (const char* name : {"uniform", "astar", "ompl", "multistart", "previous"}) {
    const RunResult r = RunCli(std::string("solve --problem ") + EXAMPLES_DIR +
                            "/problems/poles.json --initializer " + name);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
    EXPECT_THAT(r.output, HasSubstr("converged")) << name;
  }
}

// The reported case: the straight line meets a cylinder almost head-on and the optimizer
// "converges" through it on the depth map. The flights' check must reject it.
constexpr char kHeadOnProblem[] = R"({"schema": "warmstart.problem/1",
 "world": {"schema": "warmstart.world/1", "name": "one-pole", "start": [0, 0, 2], "goal": [10, 0, 2],
   "bounds": {"min": [-1, -5, 0], "max": [11, 5, 5]},
   "obstacles": [{"type": "cylinder", "center": [4, 0.05, 2], "radius": 0.5, "height": 4}]},
 "map_source": "depth", "pose": {"position": [0, 0, 2], "yaw_rad": 0},
 "start": {"position": [0, 0, 2], "velocity": [0.5, 0, 0]},
 "target": {"position": [8, 0, 2], "velocity": [0, 0, 0]}})";

// The rows of a `solve` table (after its title and header line), split on whitespace.
std::vector<std::vector<std::string>> TableRows(const std::string& output) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(output);
  std::string line;
  bool in_table = false;
  while (std::getline(lines, line)) {
    if (line.rfind("initializer ", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("skipped ", 0) == 0 || line.rfind("wrote ", 0) == 0) continue;
    std::istringstream words(line);
    std::vector<std::string> row;
    for (std::string w; words >> w;) row.push_back(w);
    rows.push_back(row);
  }
  return rows;
}

TEST(CliSolveTest, SeveralInitializersGiveOneTableAndOneJsonEntryEach) {
  const std::string problem = std::string(EXAMPLES_DIR) + "/problems/poles.json";
  const std::vector<std::string> names = {"uniform", "astar", "multistart"};
  const RunResult text =
      RunCli("solve --problem " + problem + " --initializer uniform,astar,multistart");
  ASSERT_EQ(text.exit_code, 0) << text.output;
  EXPECT_THAT(text.output, HasSubstr("with 3 initializers: 3 accepted"));
  EXPECT_THAT(text.output, HasSubstr("initializer  iterations  evaluations  stop"));
  const RunResult json =
      RunCli("solve --problem " + problem + " --initializer uniform,astar,multistart --json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  const auto j = nlohmann::json::parse(json.output);
  EXPECT_EQ(j["schema"], "warmstart.solve-comparison/1");
  EXPECT_EQ(j["accepted_count"], 3);
  EXPECT_TRUE(j["skipped"].empty());
  ASSERT_EQ(j["solves"].size(), 3u);
  const auto rows = TableRows(text.output);
  ASSERT_EQ(rows.size(), 3u) << text.output;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& entry = j["solves"][i];
    EXPECT_EQ(entry["schema"], "warmstart.solve/1");
    EXPECT_EQ(entry["initializer"], names[i]);
    EXPECT_EQ(j["initializers"][i], names[i]);
    EXPECT_FALSE(entry.contains("history"));  // only under --history
    // These initializers are deterministic: the table shows the record's numbers.
    ASSERT_EQ(rows[i].size(), 9u) << text.output;
    EXPECT_EQ(rows[i][0], names[i]);
    EXPECT_EQ(rows[i][1], std::to_string(entry["iterations"].get<int>()));
    EXPECT_EQ(rows[i][2], std::to_string(entry["evaluations"].get<int>()));
    EXPECT_EQ(rows[i][3], entry["stop_reason"]);
    EXPECT_NEAR(std::stod(rows[i][7]), entry["cost"]["total"].get<double>(),
                1e-5 * entry["cost"]["total"].get<double>());
    EXPECT_EQ(rows[i][8], "yes");
  }
  // One initializer keeps the one-line summary and the plain warmstart.solve/1 record.
  const RunResult one = RunCli("solve --problem " + problem + " --initializer astar");
  EXPECT_THAT(one.output, ::testing::StartsWith("solve " + problem + " with astar: converged"));
}

TEST(CliSolveTest, ARejectedPlanAmongSeveralIsARowNotAFailure) {
  const std::string problem = WriteFile("head-on.json", kHeadOnProblem);
  const RunResult r = RunCli("solve --problem " + problem + " --initializer uniform,astar");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto rows = TableRows(r.output);
  ASSERT_EQ(rows.size(), 2u) << r.output;
  EXPECT_EQ(rows[0].back(), "(map_clearance)");  // "no (map_clearance)"
  EXPECT_EQ(rows[1].back(), "yes");
  EXPECT_THAT(r.output, HasSubstr("with 2 initializers: 1 accepted"));
}

TEST(CliSolveTest, AllSolvesEveryRegisteredInitializerAndSaysWhatItSkipped) {
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  // A model file that is missing makes the neural initializers unable to run: skipped, saying why.
  const RunResult r =
      RunCli(std::string("--plugin ") + GOOD_PLUGIN_PATH + " solve --problem " + problem +
             " --all --json --params '{\"neural\": {\"model_path\": \"/nonexistent/m.pt\"}}'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  std::vector<std::string> solved, skipped;
  for (const auto& name : j["initializers"]) solved.push_back(name);
  for (const auto& s : j["skipped"]) {
    skipped.push_back(s["initializer"]);
    EXPECT_FALSE(s["reason"].get<std::string>().empty());
  }
  EXPECT_THAT(solved, ::testing::IsSupersetOf({"astar", "multistart", "ompl", "plugin-uniform",
                                               "previous", "uniform"}));
  EXPECT_THAT(skipped, ::testing::Contains("neural"));
  EXPECT_EQ(solved.size() + skipped.size(),
            nlohmann::json::parse(
                RunCli(std::string("--plugin ") + GOOD_PLUGIN_PATH + " list --json").output)
                .size());
  EXPECT_TRUE(std::is_sorted(solved.begin(), solved.end()));  // `list` order
  const RunResult text =
      RunCli("solve --problem " + problem +
             " --all --params '{\"neural\": {\"model_path\": \"/nonexistent/m.pt\"}}'");
  EXPECT_THAT(text.output, HasSubstr("skipped neural: "));
}

TEST(CliSolveTest, BadListsOfInitializersAreInputErrors) {
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--initializer uniform,uniform", "--initializer: \"uniform\" is listed twice"},
      {"--initializer uniform,,astar", "--initializer: expected names separated by commas"},
      {"--initializer uniform,astar,", "--initializer: expected names separated by commas"},
      {"--initializer uniform,nope", "unknown initializer \"nope\""},
      {"--all --initializer uniform", "--all: give either --all or --initializer, not both"},
      {"--initializer uniform,astar --params '{\"ompl\": {}}'",
       "--params: \"ompl\" is not one of the initializers solved"},
      {"--initializer uniform,astar --params '{\"astar\": {\"colour\": 1}}'",
       "--params.astar: colour: unknown key"},
  };
  for (const auto& [args, message] : cases) {
    const RunResult r = RunCli("solve --problem " + problem + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
  }
}

TEST(CliSolveTest, TheProblemsOwnGuessIsOneOfTheInitializers) {
  std::string text = kOnePoleProblem;
  const std::string from = R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})";
  text.replace(text.find(from), from.size(),
               std::string(from) +
                   R"(, "initial_guess": {"waypoints": [[2, 1], [3, 1]], "durations_s": [2, 1, 1]})");
  const std::string problem = WriteFile("guess.json", text);
  const auto all = nlohmann::json::parse(RunCli("solve --problem " + problem + " --all --json").output);
  ASSERT_GE(all["initializers"].size(), 2u);
  EXPECT_EQ(all["initializers"][0], "initial_guess");
  const RunResult listed =
      RunCli("solve --problem " + problem + " --initializer initial_guess,uniform");
  EXPECT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_EQ(TableRows(listed.output).size(), 2u) << listed.output;
}

TEST(CliSolveTest, TheSvgDrawsEachGuessAndSolutionWithALegend) {
  const std::string problem = std::string(EXAMPLES_DIR) + "/problems/poles.json";
  const std::string svg_path = TestPath("solves.svg");
  const RunResult r = RunCli("solve --problem " + problem +
                             " --initializer uniform,astar,multistart --svg " + svg_path);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote " + svg_path));
  std::ifstream in(svg_path);
  ASSERT_TRUE(in) << svg_path;
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto count = [&svg](const std::string& what) {
    int n = 0;
    for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  for (const char* name : {"uniform", "astar", "multistart"}) {
    EXPECT_EQ(count(std::string("<g class=\"legend-entry\" data-initializer=\"") + name + "\">"), 1)
        << name;
    EXPECT_EQ(count(std::string("<g class=\"solve\" data-initializer=\"") + name + "\">"), 1)
        << name;
  }
  EXPECT_EQ(count("<polyline class=\"solution\""), 3);
  EXPECT_EQ(count("<polyline class=\"guess\""), 5);  // multistart optimizes three starts
  for (const char* part :
       {"class=\"problem-start\"", "class=\"problem-target\"", "class=\"axes\"", ">x (m)</text>",
        ">y (m)</text>", "class=\"cylinder\"", "initial guess (dashed)", "solution (solid)"}) {
    EXPECT_THAT(svg, HasSubstr(part));
  }
  // One initializer draws the same picture of its one solve; its output is unchanged.
  const RunResult one = RunCli("solve --problem " + problem + " --svg " + svg_path);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_THAT(one.output, HasSubstr("with uniform: converged"));
  EXPECT_THAT(one.output, HasSubstr("wrote " + svg_path));
  const RunResult bad = RunCli("solve --problem " + problem + " --svg /nonexistent/dir/x.svg");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("--svg: /nonexistent/dir/x.svg: cannot write file"));
}

TEST(CliSolveTest, TheHistoryHasOneEntryPerIterationAndEndsAtTheReportedCost) {
  std::string reference = kOnePoleProblem;
  const std::string from = R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})";
  reference.replace(reference.find(from), from.size(),
                    std::string(from) + R"(, "optimizer": {"preset": "reference"})");
  for (const std::string& problem :
       {WriteFile("good.json", kOnePoleProblem), WriteFile("reference.json", reference)}) {
    const RunResult r = RunCli("solve --problem " + problem +
                               " --initializer uniform,astar,multistart --history --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const auto& entry : nlohmann::json::parse(r.output)["solves"]) {
      ASSERT_TRUE(entry.contains("history")) << entry["initializer"];
      const auto& h = entry["history"];
      const size_t n = entry["iterations"].get<size_t>() + 1;  // the guess, then each iteration
      EXPECT_EQ(h["iteration"].size(), n) << entry["initializer"];
      EXPECT_EQ(h["cost"].size(), n);
      EXPECT_EQ(h["gradient_norm"].size(), n);
      EXPECT_EQ(h["iteration"][0], 0);
      EXPECT_EQ(h["cost"].front().get<double>(), entry["initial_cost"]["total"].get<double>());
      EXPECT_EQ(h["cost"].back().get<double>(), entry["cost"]["total"].get<double>());
      for (const auto& c : entry["candidates"]) EXPECT_TRUE(c.contains("history"));
    }
  }
  // One initializer: the same record plus "history", and the same solve.
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  auto plain = nlohmann::json::parse(RunCli("solve --problem " + problem + " --json").output);
  auto traced =
      nlohmann::json::parse(RunCli("solve --problem " + problem + " --json --history").output);
  ASSERT_TRUE(traced.contains("history"));
  EXPECT_EQ(traced["history"]["cost"].size(), traced["iterations"].get<size_t>() + 1);
  traced.erase("history");
  traced["candidates"][0].erase("history");
  for (auto* j : {&plain, &traced}) {  // timings differ from run to run
    for (const char* key : {"init_time_ms", "opt_time_ms", "total_time_ms", "init_cpu_ms",
                            "opt_cpu_ms", "candidates"}) {
      j->erase(key);
    }
  }
  EXPECT_EQ(plain, traced);
}

TEST(CliSolveTest, BadProblemFilesNameFileKeyAndExpectation) {
  struct Case {
    std::string edit_from, edit_to, message;
  };
  const std::vector<Case> cases = {
      {R"("schema": "warmstart.problem/1",)", R"("schema": "warmstart.problem/1", "colour": 1,)",
       "colour: unknown key"},
      {R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})", R"("target": {})",
       "target.position: required key is missing"},
      {R"("velocity": [0.5, 0, 0])", R"("velocity": "fast")",
       "start.velocity: expected an array of 3 finite numbers"},
      {R"("start": {"position": [0, 0, 2])", R"("start": {"position": [0, 1e999, 2])",
       "bad.json"},
      {R"("start": {"position": [0, 0, 2])", R"("start": {"position": [2.5, 0.1, 2])",
       "start.position: expected a point outside every obstacle"},
      {R"("radius": 0.4)", R"("radius": -0.4)", "radius"},
      {R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})",
       R"("target": {"position": [5, 0, 2]}, "initial_guess": {"waypoints": [[2, 1], [3, 1]], "durations_s": [9, 1, 1]})",
       "initial_guess.durations_s[0]: expected a duration in [0.5"},
      {R"("target": {"position": [5, 0, 2], "velocity": [0.8, 0, 0]})",
       R"("target": {"position": [5, 0, 2]}, "optimizer": {"weight_time": -1})",
       "optimizer.weight_time: expected a number >= 0"},
  };
  for (const auto& c : cases) {
    std::string text = kOnePoleProblem;
    const auto at = text.find(c.edit_from);
    ASSERT_NE(at, std::string::npos) << c.edit_from;
    text.replace(at, c.edit_from.size(), c.edit_to);
    const std::string path = WriteFile("bad.json", text);
    const RunResult r = RunCli("solve --problem " + path);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("bad.json")) << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << r.output;
  }
  const RunResult missing = RunCli("solve --problem /nonexistent/p.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/p.json: cannot open"));
}

TEST(CliSolveTest, UnknownInitializerListsTheKnownOnes) {
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const RunResult r = RunCli("solve --problem " + problem + " --initializer nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("unknown initializer \"nope\" (known: astar"));
}

TEST(CliSolveTest, DepthMapSolveUsesOneRenderedViewAndRecordsThePolicy) {
  std::string text = kOnePoleProblem;
  const std::string from = R"("start": {"position": [0, 0, 2])";
  text.replace(text.find(from), from.size(),
               R"("map_source": "depth", "pose": {"position": [0, 0, 2], "yaw_rad": 0},
  "start": {"position": [0, 0, 2])");
  const std::string problem = WriteFile("depth.json", text);
  const RunResult r = RunCli("solve --problem " + problem + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["map_source"], "depth");
  EXPECT_EQ(j["map_policy"], "free");
  EXPECT_EQ(j["status"], "converged");
  ASSERT_TRUE(j.contains("depth_map"));
  EXPECT_GT(j["depth_map"]["occupied_cells"].get<int>(), 10);  // the pole ahead
  EXPECT_GT(j["depth_map"]["free_cells"].get<int>(), 100);
  EXPECT_GT(j["depth_map"]["hit_fraction"].get<double>(), 0.0);
  EXPECT_EQ(j["depth_map"]["mapping"]["layout"], "2d");
  EXPECT_EQ(j["depth_map"]["mapping"]["band_min_z_m"], 1.5);
  // The known map records its own policy name.
  const RunResult known =
      RunCli("solve --problem " + WriteFile("good.json", kOnePoleProblem) + " --json");
  ASSERT_EQ(known.exit_code, 0) << known.output;
  EXPECT_EQ(nlohmann::json::parse(known.output)["map_policy"], "known");
  EXPECT_FALSE(nlohmann::json::parse(known.output).contains("depth_map"));
}

TEST(CliSolveTest, ACollidingSolutionIsRejectedNeverOk) {
  const std::string problem = WriteFile("head-on.json", kHeadOnProblem);
  const RunResult r = RunCli("solve --problem " + problem + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_FALSE(j["ok"].get<bool>());
  EXPECT_FALSE(j["accepted"].get<bool>());
  EXPECT_EQ(j["rejection_reason"], "map_clearance");
  EXPECT_LT(j["map_clearance_m"].get<double>(), 0.25);
  const RunResult text = RunCli("solve --problem " + problem);
  EXPECT_THAT(text.output, HasSubstr("REJECTED: map_clearance"));
  // An accepted solve records its clearance on its own map and passes the same check.
  const RunResult good =
      RunCli("solve --problem " + WriteFile("good.json", kOnePoleProblem) + " --json");
  ASSERT_EQ(good.exit_code, 0) << good.output;
  const auto g = nlohmann::json::parse(good.output);
  EXPECT_TRUE(g["accepted"].get<bool>());
  EXPECT_EQ(g["rejection_reason"], "");
  EXPECT_GE(g["map_clearance_m"].get<double>(), 0.25);
  EXPECT_GT(g["max_speed_mps"].get<double>(), 0.1);
  // A speed limit far below what the solution flies is a "limits" rejection.
  const RunResult slow = RunCli("solve --problem " + WriteFile("good.json", kOnePoleProblem) +
                                " --json --accept-max-speed-ratio 0.1");
  EXPECT_EQ(slow.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(slow.output)["rejection_reason"], "limits");
}

const char* kPoses = R"([{"position": [0, 0, 2], "yaw_rad": 0}, [1, 0, 2, 0], [2, 0, 2, 0.1]])";

TEST(CliMapTest, WritesJsonAndPngMaps) {
  const std::string poses = WriteFile("poses.json", kPoses);
  const std::string json_path = ::testing::TempDir() + "/cli-map.json";
  const RunResult r =
      RunCli("map --scene poles --seed 1 --poses " + poses + " -o " + json_path + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto stats = nlohmann::json::parse(r.output);
  EXPECT_EQ(stats["frames"], 3);
  EXPECT_EQ(stats["unknown_policy"], "free");
  EXPECT_GT(stats["occupied_cells"].get<int>(), 10);
  EXPECT_GT(stats["free_cells"].get<int>(), 1000);
  EXPECT_GT(stats["unknown_cells"].get<int>(), 1000);
  std::ifstream in(json_path);
  ASSERT_TRUE(in) << json_path;
  const auto map = nlohmann::json::parse(in);
  EXPECT_EQ(map["schema"], "warmstart.map/1");
  EXPECT_EQ(map["frames_integrated"], 3);
  EXPECT_EQ(map["unknown_policy"], "free");
  int occupied = 0;
  for (const auto& code : map["occupancy"]) occupied += code == 1 ? 1 : 0;
  EXPECT_EQ(occupied, stats["occupied_cells"].get<int>());

  // PNG, with a mapping file and a --set override on top; plain-text summary.
  const std::string config = WriteFile("mapping.json", R"({"unknown_policy": "occupied"})");
  const std::string png_path = ::testing::TempDir() + "/cli-map.png";
  const RunResult png = RunCli("map --scene poles --seed 1 --poses " + poses + " -o " + png_path +
                               " --mapping " + config + " --set resolution_m=0.2");
  ASSERT_EQ(png.exit_code, 0) << png.output;
  EXPECT_THAT(png.output, HasSubstr("mapped 3 frames of poles seed 1 into 200x120x1 cells"));
  EXPECT_THAT(png.output, HasSubstr("unknown occupied"));
  EXPECT_THAT(png.output, HasSubstr("occupied "));
  EXPECT_THAT(png.output, HasSubstr("ms/frame"));
  EXPECT_TRUE(std::ifstream(png_path).good());
  EXPECT_TRUE(std::ifstream(::testing::TempDir() + "/cli-map-esdf.png").good());
}

TEST(CliMapTest, BadInputNamesFileAndEntry) {
  struct Case {
    std::string poses, extra, message;
  };
  const std::vector<Case> cases = {
      {R"({"position": [0, 0, 2]})", "", "poses.json: top level: expected an array of poses"},
      {R"([[0, 0, 2, 0], [1, 0, 2]])", "", "poses.json: [1]: expected [x, y, z, yaw_rad]"},
      {R"([[0, 0, 2, 0], "north"])", "", "poses.json: [1]: expected {\"position\""},
      {R"([{"position": [0, 0], "yaw_rad": 0}])", "", "poses.json: [0].position: expected"},
      {R"([{"position": [0, 0, 2], "yaw_rad": 0, "roll": 1}])", "",
       "poses.json: [0].roll: unknown key"},
      {R"([{"position": [0, 0, 2]}])", "", "poses.json: [0].yaw_rad: required key is missing"},
      {"[]", "", "poses.json: expected at least one pose"},
      {"[[0, 0, 2, 0]]", "--set colour=1", "--set: colour: unknown key"},
      {"[[0, 0, 2, 0]]", "--set unknown_policy=maybe", "--set: unknown_policy"},
  };
  for (const auto& c : cases) {
    const std::string poses = WriteFile("poses.json", c.poses);
    const RunResult r = RunCli("map --scene poles --seed 1 --poses " + poses + " -o " +
                               ::testing::TempDir() + "/bad-map.json " + c.extra);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << r.output;
  }
  const std::string poses = WriteFile("poses.json", kPoses);
  const RunResult extension = RunCli("map --scene poles --poses " + poses + " -o map.txt");
  EXPECT_EQ(extension.exit_code, 2);
  EXPECT_THAT(extension.output,
              HasSubstr("--output: expected a file name ending in .json or .png"));
  const std::string config = WriteFile("mapping.json", R"({"resolution_m": 0})");
  const RunResult bad_config = RunCli("map --scene poles --poses " + poses + " -o " +
                                      ::testing::TempDir() + "/bad-map.json --mapping " + config);
  EXPECT_EQ(bad_config.exit_code, 2);
  EXPECT_THAT(bad_config.output, HasSubstr("mapping.json: resolution_m: expected"));
  const RunResult no_world = RunCli("map --poses " + poses + " -o map.json");
  EXPECT_EQ(no_world.exit_code, 2);
  EXPECT_THAT(no_world.output, HasSubstr("give --world FILE or --scene NAME"));
  const RunResult missing = RunCli("map --scene poles --poses /nonexistent/poses.json -o map.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.output, HasSubstr("/nonexistent/poses.json: cannot open"));
}

TEST(CliListTest, ListsEveryInitializerWithDefaults) {
  const RunResult r = RunCli("list --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  std::vector<std::string> names;
  for (const auto& entry : j) names.push_back(entry["name"]);
  EXPECT_THAT(names, ::testing::IsSupersetOf({"astar", "multistart", "ompl", "previous", "uniform"}));
}

TEST(CliPluginTest, PluginInitializersAppearAndRun) {
  const RunResult listed = RunCli(std::string("--plugin ") + GOOD_PLUGIN_PATH + " list");
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output, HasSubstr("plugin-uniform"));
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const RunResult solved = RunCli(std::string("--plugin ") + GOOD_PLUGIN_PATH + " solve --problem " +
                               problem + " --initializer plugin-uniform");
  EXPECT_EQ(solved.exit_code, 0) << solved.output;
  const RunResult bad = RunCli("--plugin /nonexistent/libp.so list");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("/nonexistent/libp.so: cannot load plugin"));
}

// --plugin after the subcommand means the same: the library is loaded before the command runs.
TEST(CliPluginTest, PluginAfterTheSubcommandIsLoadedToo) {
  const RunResult listed = RunCli(std::string("list --plugin ") + GOOD_PLUGIN_PATH);
  ASSERT_EQ(listed.exit_code, 0) << listed.output;
  EXPECT_THAT(listed.output, HasSubstr("plugin-uniform"));
  const std::string problem = WriteFile("good.json", kOnePoleProblem);
  const RunResult solved = RunCli("solve --problem " + problem +
                                  " --initializer plugin-uniform --plugin=" + GOOD_PLUGIN_PATH);
  EXPECT_EQ(solved.exit_code, 0) << solved.output;
  const RunResult bad = RunCli("list --plugin /nonexistent/libp.so");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("/nonexistent/libp.so: cannot load plugin"));
}

// A sweep naming an initializer no loaded library provides: the file, the entry, the hint.
TEST(CliPluginTest, AnInitializerFromNoLoadedPluginSaysToPassIt) {
  const std::string sweep = WriteFile(
      "sweep.json", R"({"schema": "warmstart.sweep/1", "name": "p", "scenes": ["poles"],
                        "planners": ["uniform", {"initializer": "plugin-uniform"}]})");
  const std::string out = TestPath("out");
  const RunResult without = RunCli("sweep " + sweep + " --out " + out);
  EXPECT_EQ(without.exit_code, 2);
  EXPECT_THAT(without.output, HasSubstr(sweep + ": planners[1].initializer: unknown initializer "
                                        "\"plugin-uniform\" (known: astar,"));
  EXPECT_THAT(without.output, HasSubstr("is it from a plugin? pass --plugin LIB"));
  // With --plugin after the subcommand, planners[1] passes the up-front check; a bad key of the
  // next entry's params is then named by file and key path (and nothing runs).
  const std::string bad_params = WriteFile(
      "bad-params.json", R"({"schema": "warmstart.sweep/1", "name": "p", "scenes": ["poles"],
                             "planners": ["uniform", "plugin-uniform",
                                          {"initializer": "astar", "params": {"resolution": 1}}]})");
  const RunResult with = RunCli("sweep " + bad_params + " --out " + out + " --plugin " +
                                GOOD_PLUGIN_PATH);
  EXPECT_EQ(with.exit_code, 2);
  EXPECT_THAT(with.output, HasSubstr(bad_params + ": planners[2].params.resolution: unknown key, "
                                     "did you mean \"resolution_m\"?"));
  const RunResult fly = RunCli("fly --scene poles --initializer plugin-uniform");
  EXPECT_EQ(fly.exit_code, 2);
  EXPECT_THAT(fly.output, HasSubstr("is it from a plugin? pass --plugin LIB"));
}

}  // namespace

const char* kShortWorld = R"({"schema": "warmstart.world/1", "name": "short", "start": [0, 0, 2],
  "goal": [8, 0, 2], "bounds": {"min": [-2, -5, 0], "max": [10, 5, 5]},
  "obstacles": [{"type": "cylinder", "center": [4, 0.2, 2], "radius": 0.4, "height": 4}]})";

TEST(CliFlyTest, FliesAndWritesRecordTraceAndSvg) {
  const std::string world = WriteFile("short.world.json", kShortWorld);
  const std::string trace = WriteFile("trace.json", "");
  const std::string svg = WriteFile("flight.svg", "");
  const RunResult r = RunCli("fly --world " + world + " --initializer uniform --run-seed 3 --json" +
                             " --set map.pixel_stride=4 --trace " + trace + " --svg " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote " + trace + "\n"));
  EXPECT_THAT(r.output, HasSubstr("wrote " + svg + "\n"));
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["schema"], "warmstart.flight/1");
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["run_seed"], 3);
  EXPECT_EQ(j["config"]["map"]["pixel_stride"], 4);
  std::ifstream trace_in(trace);
  const auto t = nlohmann::json::parse(trace_in);
  EXPECT_EQ(t["schema"], "warmstart.flight_trace/1");
  std::ifstream svg_in(svg);
  const std::string svg_text((std::istreambuf_iterator<char>(svg_in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(svg_text, HasSubstr("class=\"flown\""));
  EXPECT_THAT(svg_text, HasSubstr("<text id=\"title\""));
  EXPECT_THAT(svg_text, HasSubstr("planner uniform | run seed 3"));

  const RunResult line = RunCli("fly --world " + world + " --set map.pixel_stride=4");
  EXPECT_EQ(line.exit_code, 0) << line.output;
  EXPECT_THAT(line.output, HasSubstr("success"));
}

TEST(CliFlyTest, BadOverridesAndMissingWorldAreInputErrors) {
  RunResult r = RunCli("fly --scene poles --seed 1 --set flight.no_such_key=1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("flight.no_such_key: unknown key"));
  r = RunCli("fly --initializer uniform");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--scene"));
  r = RunCli("fly --scene poles --initializer nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("nope"));
}

namespace {

// ---- world import-sdf, stats, diff ------------------------------------------------------------

// TEMP/<test>-models/my_box/{model.config, model.sdf}; returns TEMP/<test>-models.
std::string WriteModelDirectory() { return warmstart::testing::WriteMyBoxModel(TestPath("models")); }

// As Gazebo's GUI saves it: three clones of one box whose definitions all sit at x = 3, moved by
// the user to x = 3, 6, 9 (the saved <state>), and an included my_box.
constexpr char kSavedClonesWorld[] = R"(<?xml version='1.0'?>
<sdf version='1.6'>
  <world name='default'>
    <model name='box'><pose frame=''>3 0 0.5 0 -0 0</pose><link name='link'>
      <collision name='collision'><geometry><box><size>1 1 1</size></box></geometry></collision>
    </link></model>
    <model name='box_clone'><pose frame=''>3 0 0.5 0 -0 0</pose><link name='link'>
      <collision name='collision'><geometry><box><size>1 1 1</size></box></geometry></collision>
    </link></model>
    <model name='box_clone_0'><pose frame=''>3 0 0.5 0 -0 0</pose><link name='link'>
      <collision name='collision'><geometry><box><size>1 1 1</size></box></geometry></collision>
    </link></model>
    <include><uri>model://my_box</uri><name>post</name><pose>12 2 0 0 0 0</pose></include>
    <state world_name='default'>
      <sim_time>5 0</sim_time>
      <model name='box'><pose frame=''>3 0 0.5 0 -0 0</pose><scale>1 1 1</scale>
        <link name='link'><pose frame=''>3 0 0.5 0 -0 0</pose></link></model>
      <model name='box_clone'><pose frame=''>6 0 0.5 0 -0 0</pose><scale>1 1 1</scale>
        <link name='link'><pose frame=''>6 0 0.5 0 -0 0</pose></link></model>
      <model name='box_clone_0'><pose frame=''>9 0 0.5 0 -0 0</pose><scale>1 1 1</scale>
        <link name='link'><pose frame=''>9 0 0.5 0 -0 0</pose></link></model>
    </state>
  </world>
</sdf>
)";

std::vector<double> CentreXs(const std::string& world_json_file) {
  std::ifstream in(world_json_file);
  const auto j = nlohmann::json::parse(in);
  std::vector<double> xs;
  for (const auto& o : j["obstacles"]) xs.push_back(o["center"][0].get<double>());
  return xs;
}

TEST(CliWorldTest, ImportSdfAppliesTheSavedStateAndFindsIncludes) {
  unsetenv("GAZEBO_MODEL_PATH");
  unsetenv("SDF_PATH");
  const std::string models = WriteModelDirectory();
  const std::string world = WriteFile("clones.world", kSavedClonesWorld);
  const std::string out = WriteFile("clones.json", "");
  RunResult r = RunCli("world import-sdf " + world + " --model-path " + models + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(CentreXs(out), (std::vector<double>{3, 6, 9, 12}));

  r = RunCli("world import-sdf " + world + " -o " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("clones.world: <include> model://my_box: model not found; "
                                  "searched no model directory"));

  setenv("GAZEBO_MODEL_PATH", ("/nonexistent:" + models).c_str(), 1);
  r = RunCli("world import-sdf " + world + " -o " + out);
  unsetenv("GAZEBO_MODEL_PATH");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(CentreXs(out), (std::vector<double>{3, 6, 9, 12}));
}

// render, map and fly take a Gazebo world file directly, placed as Gazebo places it.
TEST(CliWorldTest, RenderReadsASavedGazeboWorld) {
  unsetenv("GAZEBO_MODEL_PATH");
  unsetenv("SDF_PATH");
  const std::string models = WriteModelDirectory();
  const std::string world = WriteFile("render-clones.world", kSavedClonesWorld);
  const std::string png = TestPath("render-clones.png");
  RunResult r = RunCli("render --world " + world + " --pose 0,0,1,0 -o " + png + " --json");
  EXPECT_EQ(r.exit_code, 2) << r.output;  // the include is not found without a model path
  EXPECT_THAT(r.output, HasSubstr("model://my_box"));
  setenv("GAZEBO_MODEL_PATH", models.c_str(), 1);
  r = RunCli("render --world " + world + " --pose 0,0,1,0 -o " + png + " --json");
  unsetenv("GAZEBO_MODEL_PATH");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(png));
}

// 10 x 10 m; at z = 2 only the 2 x 2 m box cuts the plane: 400 of 10000 samples.
constexpr char kSmallWorld[] = R"({"schema": "warmstart.world/1", "name": "small",
  "start": [1, 1, 2], "goal": [9, 9, 2], "bounds": {"min": [0, 0, 0], "max": [10, 10, 5]},
  "obstacles": [{"type": "box", "center": [5, 5, 2], "size": [2, 2, 4], "yaw": 0},
                {"type": "cylinder", "center": [8, 2, 0.5], "radius": 0.5, "height": 1}]})";

TEST(CliWorldTest, StatsCountsObstaclesAndTheFreeFractionOfTheFlightPlane) {
  const std::string world = WriteFile("small.json", kSmallWorld);
  RunResult r = RunCli("world stats " + world);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("obstacles: 2 (box 1, cylinder 1)"));
  EXPECT_THAT(r.output, HasSubstr("bounds: x [0, 10] y [0, 10] z [0, 5] m"));
  EXPECT_THAT(r.output, HasSubstr("flight plane z = 2 m: free fraction 0.96 (9600 of 10000 "
                                  "samples, 100 x 100 cells of at most 0.1 m)"));
  r = RunCli("world stats " + world + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["schema"], "warmstart.world-stats/1");
  EXPECT_EQ(j["obstacles_by_type"]["box"], 1);
  EXPECT_EQ(j["flight_plane"]["free_fraction"], 0.96);
  EXPECT_EQ(j["flight_plane"]["samples"], 10000);

  const std::string models = WriteModelDirectory();
  const std::string saved = WriteFile("clones.world", kSavedClonesWorld);
  r = RunCli("world stats " + saved + " --model-path " + models + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(r.output)["obstacle_count"], 4);
  EXPECT_EQ(RunCli("world stats /nonexistent/w.json").exit_code, 2);
}

TEST(CliWorldTest, DiffReportsTheLargestDisplacementSizeChangesAndUnmatched) {
  const std::string a = WriteFile("a.json", kSmallWorld);
  std::string moved_text = kSmallWorld;
  moved_text.replace(moved_text.find("[5, 5, 2]"), 9, "[7, 5, 2]");
  const std::string moved = WriteFile("moved.json", moved_text);
  RunResult r = RunCli("world diff " + a + " " + moved);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("matched 2 obstacles by order"));
  EXPECT_THAT(r.output,
              HasSubstr("largest displacement: 2 m, A[0] (box) (5, 5, 2) -> B[0] (7, 5, 2)"));
  EXPECT_THAT(r.output, HasSubstr("size changes: none"));
  EXPECT_THAT(r.output, HasSubstr("unmatched in A: none"));
  r = RunCli("world diff " + a + " " + moved + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["schema"], "warmstart.world-diff/1");
  EXPECT_EQ(j["matching"], "order");
  EXPECT_EQ(j["max_displacement_m"], 2.0);
  EXPECT_EQ(j["max_displacement"]["index_a"], 0);

  // B: the cylinder dropped, the box grown, a sphere added.
  std::string other_text = kSmallWorld;
  other_text.replace(other_text.find("[2, 2, 4]"), 9, "[3, 2, 4]");
  other_text.replace(other_text.find(R"({"type": "cylinder")"), std::string::npos,
                     R"({"type": "sphere", "center": [1, 9, 1], "radius": 0.5}]})");
  const std::string other = WriteFile("other.json", other_text);
  r = RunCli("world diff " + a + " " + other + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["matching"], "nearest");
  EXPECT_EQ(j["size_changes"].size(), 1u);
  EXPECT_EQ(j["size_changes"][0]["size_to"], nlohmann::json::parse("[3, 2, 4]"));
  EXPECT_EQ(j["unmatched_a"][0]["type"], "cylinder");
  EXPECT_EQ(j["unmatched_b"][0]["type"], "sphere");
  r = RunCli("world diff " + a + " " + other);
  EXPECT_THAT(r.output, HasSubstr("A[0] (box) -> B[0]: [2, 2, 4] -> [3, 2, 4] m"));
  EXPECT_THAT(r.output, HasSubstr("unmatched in A: A[1] (cylinder) at (8, 2, 0.5)"));
  EXPECT_THAT(r.output, HasSubstr("unmatched in B: B[1] (sphere) at (1, 9, 1)"));

  // A saved Gazebo world against its own import: nothing moved.
  const std::string models = WriteModelDirectory();
  const std::string saved = WriteFile("clones.world", kSavedClonesWorld);
  const std::string imported = WriteFile("clones.json", "");
  ASSERT_EQ(
      RunCli("world import-sdf " + saved + " --model-path " + models + " -o " + imported).exit_code,
      0);
  r = RunCli("world diff " + saved + " " + imported + " --model-path " + models);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("largest displacement: 0 m"));
}

}  // namespace
