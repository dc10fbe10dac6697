// The calibration table on synthetic flight records of two profiles, values chosen next to the
// edges of their bands.

#include "reports/calibration_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"

namespace warmstart::reports {
namespace {

using ::testing::HasSubstr;

constexpr char kPaperFaithful[] = "paper-faithful";

// A flight on poles under `profile` ("" for none: the default profile, ideal vehicle).
nlohmann::json Flight(const std::string& profile, const std::string& planner, int run, bool success,
                      const std::string& scene = "poles") {
  nlohmann::json config = {{"flight", {{"retry", "paper"}}}, {"vehicle", {{"mass_kg", 1.0}}}};
  if (!profile.empty()) {
    config["flight"]["profile"] = profile;
    config["vehicle"]["model"] = "px4-iris";
  }
  return {{"schema", "warmstart.flight/1"},
          {"key", profile + "|" + scene + "|" + planner + "|" + std::to_string(run)},
          {"config_hash", "hash-" + profile},
          {"scene", scene},
          {"planner", planner},
          {"world_seed", 1},
          {"run_seed", run},
          {"success", success},
          {"failure_reason", success ? "" : "collision"},
          {"config", config}};
}

nlohmann::json PlanningFlight(const std::string& profile, const std::string& planner, int run,
                              bool success, double iterations, double replan_ms, double cost) {
  nlohmann::json r = Flight(profile, planner, run, success);
  r["mean_iterations"] = iterations;
  r["mean_replan_time_ms"] = replan_ms;
  r["trajectory_cost"] = cost;
  return r;
}

nlohmann::json TrackingFlight(const std::string& planner, int run, double position_m,
                              double velocity_mps) {
  nlohmann::json r = Flight("", planner, run, true);
  r["tracking_rmse_position_m"] = position_m;
  r["tracking_rmse_velocity_mps"] = velocity_mps;
  r["late_splices"] = 0;
  return r;
}

// Poles, against the paper's Baseline success 0.9, iterations 10.6 (band 7.42 .. 13.78), cost
// 39.1 (27.37 .. 50.83), NEO's changes -20.2% iterations and -33.5% replanning time (+-10
// points), RMSE without / with 0.23 / 0.13 m and 0.21 / 0.08 m/s (a factor 1.5):
//   default: Baseline 3 of 4 successes (0.75: on the band's edge), 13.77 iterations (just
//   inside), cost 50.8 (just inside); NEO 25% fewer iterations (inside), half the replanning
//   time (outside); tracking 0.33 / 0.15 m (ratio 2.2) and 0.32 (just outside 0.315) / 0.12 m/s
//   (ratio 2.67, outside).
//   paper-faithful: Baseline 2 of 4 successes plus a crashed run without config (0.4), 13.79
//   iterations (just outside), cost 27.3 (just outside); NEO 10% fewer iterations (just outside
//   -10.2%), 30% less replanning time (inside); no tracking flights.
// Records of another label or of a scene the paper does not have are left out.
std::vector<nlohmann::json> TwoProfiles() {
  std::vector<nlohmann::json> runs;
  for (int run = 0; run < 4; ++run) {
    runs.push_back(PlanningFlight("", "Baseline", run, run != 3, 13.77, 2.0, 50.8));
    runs.push_back(PlanningFlight("", "NEO", run, true, 0.75 * 13.77, 1.0, 50.0));
  }
  for (int run = 0; run < 4; ++run) {
    runs.push_back(PlanningFlight(kPaperFaithful, "Baseline", run, run < 2, 13.79, 2.0, 27.3));
    runs.push_back(PlanningFlight(kPaperFaithful, "NEO", run, true, 0.9 * 13.79, 1.4, 30.0));
  }
  runs.push_back({{"schema", "warmstart.flight/1"},
                  {"key", "crashed"},
                  {"config_hash", std::string("hash-") + kPaperFaithful},
                  {"scene", "poles"},
                  {"planner", "Baseline"},
                  {"world_seed", 1},
                  {"run_seed", 4},
                  {"success", false},
                  {"failure_reason", "crashed"},
                  {"error", "killed by signal 9"}});
  runs.push_back(TrackingFlight("NEO dTf=0", 0, 0.30, 0.31));
  runs.push_back(TrackingFlight("NEO dTf=0", 1, 0.36, 0.33));
  runs.push_back(TrackingFlight("NEO dTf=1", 0, 0.15, 0.12));
  runs.push_back(TrackingFlight("NEO dTf=1", 1, 0.15, 0.12));
  runs.push_back(PlanningFlight("", "Geo", 0, true, 1.0, 1.0, 1.0));
  nlohmann::json elsewhere = PlanningFlight("", "Baseline", 0, true, 1.0, 1.0, 1.0);
  elsewhere["scene"] = "random-10";
  elsewhere["key"] = "random-10";
  runs.push_back(elsewhere);
  return runs;
}

const CalibrationValue& ValueOf(const CalibrationTable& table, const std::string& quantity,
                                const std::string& profile, const std::string& scene = "poles") {
  const CalibrationCell* cell = table.Find(scene, quantity);
  EXPECT_NE(cell, nullptr) << scene << " " << quantity;
  return cell->values.at(profile);
}

CalibrationVerdict VerdictOf(const CalibrationTable& table, const std::string& quantity,
                             const std::string& profile, const std::string& scene = "poles") {
  return ValueOf(table, quantity, profile, scene).verdict;
}

TEST(CalibrationTableTest, GroupsRecordsByProfileInFirstSeenOrder) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  ASSERT_EQ(table.profiles.size(), 2u);
  EXPECT_EQ(table.profiles[0].name, "default");
  EXPECT_EQ(table.profiles[1].name, kPaperFaithful);
  const CalibrationProfile* standard = table.FindProfile("default");
  EXPECT_EQ(standard->planning_flights, 8);  // Geo and random-10 left out
  EXPECT_EQ(standard->tracking_flights, 4);
  EXPECT_EQ(standard->vehicle_models, std::vector<std::string>{"ideal"});
  const CalibrationProfile* faithful = table.FindProfile(kPaperFaithful);
  EXPECT_EQ(faithful->planning_flights, 9);  // the crashed run by its config hash
  EXPECT_EQ(faithful->tracking_flights, 0);
  EXPECT_EQ(faithful->vehicle_models, std::vector<std::string>{"px4-iris"});
  // 9 scenes x 5 planning quantities + 3 scenes x 6 tracking quantities.
  EXPECT_EQ(table.cells.size(), 63u);
  EXPECT_EQ(table.Find("random-4", "position_rmse_without_m"), nullptr);
}

TEST(CalibrationTableTest, ValuesOfEachQuantity) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  auto value = [&](const std::string& quantity, const std::string& profile) {
    return ValueOf(table, quantity, profile).value;
  };
  EXPECT_DOUBLE_EQ(value("baseline_success_rate", "default"), 0.75);
  EXPECT_DOUBLE_EQ(value("baseline_iterations_per_replan", "default"), 13.77);  // successful
  EXPECT_NEAR(value("neo_iteration_change", "default"), -0.25, 1e-12);
  EXPECT_NEAR(value("neo_replan_time_change", "default"), -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(value("baseline_trajectory_cost", "default"), 50.8);
  EXPECT_NEAR(value("position_rmse_without_m", "default"), 0.33, 1e-12);
  EXPECT_NEAR(value("position_rmse_with_m", "default"), 0.15, 1e-12);
  EXPECT_NEAR(value("velocity_rmse_without_mps", "default"), 0.32, 1e-12);
  EXPECT_NEAR(value("velocity_rmse_with_mps", "default"), 0.12, 1e-12);
  EXPECT_NEAR(value("position_rmse_ratio", "default"), 0.33 / 0.15, 1e-12);
  EXPECT_NEAR(value("velocity_rmse_ratio", "default"), 0.32 / 0.12, 1e-12);
  EXPECT_DOUBLE_EQ(value("baseline_success_rate", kPaperFaithful), 0.4);  // 2 of 5
  EXPECT_DOUBLE_EQ(value("baseline_iterations_per_replan", kPaperFaithful), 13.79);
  EXPECT_NEAR(value("neo_iteration_change", kPaperFaithful), -0.1, 1e-12);
  EXPECT_NEAR(value("neo_replan_time_change", kPaperFaithful), -0.3, 1e-12);
  EXPECT_DOUBLE_EQ(value("baseline_trajectory_cost", kPaperFaithful), 27.3);
}

TEST(CalibrationTableTest, PaperNumbersAndBands) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  auto expect_cell = [&](const std::string& scene, const std::string& quantity, double paper,
                         double low, double high) {
    const CalibrationCell* cell = table.Find(scene, quantity);
    ASSERT_NE(cell, nullptr) << scene << " " << quantity;
    EXPECT_NEAR(cell->paper, paper, 1e-12) << quantity;
    EXPECT_NEAR(cell->band.low, low, 1e-12) << quantity;
    EXPECT_NEAR(cell->band.high, high, 1e-12) << quantity;
  };
  expect_cell("poles", "baseline_success_rate", 0.9, 0.75, 1.05);
  expect_cell("poles", "baseline_iterations_per_replan", 10.6, 7.42, 13.78);
  const double iteration_change = 8.46 / 10.6 - 1;
  expect_cell("poles", "neo_iteration_change", iteration_change, iteration_change - 0.1,
              iteration_change + 0.1);
  const double time_change = 0.0923 / 0.137 - 1;
  expect_cell("random-4", "neo_replan_time_change", time_change, time_change - 0.1,
              time_change + 0.1);
  expect_cell("random-9", "baseline_trajectory_cost", 38.2, 0.7 * 38.2, 1.3 * 38.2);
  expect_cell("bricks", "velocity_rmse_with_mps", 0.07, 0.07 / 1.5, 0.07 * 1.5);
  expect_cell("forest", "position_rmse_ratio", 0.28 / 0.16, 1.5, 2.5);
}

TEST(CalibrationTableTest, ValuesJustInsideAndJustOutsideTheirBands) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  const auto in = CalibrationVerdict::kInBand, out = CalibrationVerdict::kOutside;
  EXPECT_EQ(VerdictOf(table, "baseline_success_rate", "default"), in);  // on the edge
  EXPECT_EQ(VerdictOf(table, "baseline_success_rate", kPaperFaithful), out);
  EXPECT_EQ(VerdictOf(table, "baseline_iterations_per_replan", "default"), in);
  EXPECT_EQ(VerdictOf(table, "baseline_iterations_per_replan", kPaperFaithful), out);
  EXPECT_EQ(VerdictOf(table, "neo_iteration_change", "default"), in);
  EXPECT_EQ(VerdictOf(table, "neo_iteration_change", kPaperFaithful), out);
  EXPECT_EQ(VerdictOf(table, "neo_replan_time_change", "default"), out);
  EXPECT_EQ(VerdictOf(table, "neo_replan_time_change", kPaperFaithful), in);
  EXPECT_EQ(VerdictOf(table, "baseline_trajectory_cost", "default"), in);
  EXPECT_EQ(VerdictOf(table, "baseline_trajectory_cost", kPaperFaithful), out);
  EXPECT_EQ(VerdictOf(table, "position_rmse_without_m", "default"), in);
  EXPECT_EQ(VerdictOf(table, "position_rmse_with_m", "default"), in);
  EXPECT_EQ(VerdictOf(table, "velocity_rmse_without_mps", "default"), out);
  EXPECT_EQ(VerdictOf(table, "velocity_rmse_with_mps", "default"), in);  // on the edge
  EXPECT_EQ(VerdictOf(table, "position_rmse_ratio", "default"), in);
  EXPECT_EQ(VerdictOf(table, "velocity_rmse_ratio", "default"), out);

  const CalibrationBand ratio = table.Find("poles", "position_rmse_ratio")->band;
  EXPECT_TRUE(ratio.Contains(1.5));
  EXPECT_TRUE(ratio.Contains(2.5));
  EXPECT_TRUE(ratio.Contains(2.499));
  EXPECT_FALSE(ratio.Contains(1.499));
  EXPECT_FALSE(ratio.Contains(2.501));
  EXPECT_FALSE(ratio.Contains(NAN));
  const CalibrationBand rmse = table.Find("poles", "position_rmse_without_m")->band;
  EXPECT_TRUE(rmse.Contains(0.23 / 1.5 + 1e-4));
  EXPECT_FALSE(rmse.Contains(0.23 / 1.5 - 1e-4));
}

TEST(CalibrationTableTest, MissingTrackingFlightsAreNotAvailableAndNotCounted) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  for (const char* quantity :
       {"position_rmse_without_m", "position_rmse_with_m", "velocity_rmse_without_mps",
        "velocity_rmse_with_mps", "position_rmse_ratio", "velocity_rmse_ratio"}) {
    const CalibrationValue& v = ValueOf(table, quantity, kPaperFaithful);
    EXPECT_EQ(v.verdict, CalibrationVerdict::kNotAvailable) << quantity;
    EXPECT_TRUE(std::isnan(v.value)) << quantity;
  }
  // No flights on forest at all.
  EXPECT_EQ(VerdictOf(table, "baseline_success_rate", "default", "forest"),
            CalibrationVerdict::kNotAvailable);
}

TEST(CalibrationTableTest, CountsTheCellsInsideTheirBandPerProfile) {
  const CalibrationTable table = BuildCalibrationTable(TwoProfiles(), {});
  const CalibrationProfile* standard = table.FindProfile("default");
  EXPECT_EQ(standard->inside, 8);
  EXPECT_EQ(standard->judged, 11);  // the poles cells; every other scene has no flights
  const CalibrationProfile* faithful = table.FindProfile(kPaperFaithful);
  EXPECT_EQ(faithful->inside, 1);
  EXPECT_EQ(faithful->judged, 5);
}

TEST(CalibrationTableTest, MarkdownRowsBandsAndCounts) {
  const std::string md = CalibrationMarkdown(BuildCalibrationTable(TwoProfiles(), {}));
  EXPECT_THAT(md, HasSubstr("| Scene | Quantity | Paper | Band | default | verdict | "
                            "paper-faithful | verdict |\n|---|---|---:|---|---:|---|---:|---|\n"));
  EXPECT_THAT(md, HasSubstr("| poles | Baseline success rate | 0.90 | [0.75, 1.05] | 0.75 | "
                            "in band | 0.40 | outside |\n"));
  EXPECT_THAT(md, HasSubstr("| poles | NEO iterations vs Baseline | -20.2% | [-30.2%, -10.2%] | "
                            "-25.0% | in band | -10.0% | outside |\n"));
  EXPECT_THAT(md, HasSubstr("| poles | Position RMSE, dTf=0 (m) | 0.230 | [0.153, 0.345] | "
                            "0.330 | in band | n/a | n/a |\n"));
  EXPECT_THAT(md, HasSubstr("| forest | Baseline trajectory cost | 35.9 | [25.1, 46.7] | n/a | "
                            "n/a | n/a | n/a |\n"));
  EXPECT_THAT(md, HasSubstr("Baseline success rate: |here - paper| <= 0.15;"));
  EXPECT_THAT(md, HasSubstr("position and velocity RMSE: paper / 1.5 <= here <= paper x 1.5;"));
  EXPECT_THAT(md, HasSubstr("RMSE ratio dTf=0 / dTf=1: 1.5 <= here <= 2.5;"));
  EXPECT_THAT(md, HasSubstr("Baseline iterations per replan: within +-30% of the paper's;"));
  EXPECT_THAT(md, HasSubstr("Chosen here (the issue sets none): NEO's changes of iterations and "
                            "replanning time vs Baseline: within +-10 percentage points of the "
                            "paper's change; Baseline trajectory cost: within +-30% of the "
                            "paper's;"));
  EXPECT_THAT(md, HasSubstr("- default: 8 of 11 cells inside their band (8 planning flights, 4 "
                            "tracking flights; vehicle ideal)\n"));
  EXPECT_THAT(md, HasSubstr("- paper-faithful: 1 of 5 cells inside their band"));
}

TEST(CalibrationTableTest, JsonHasBandsCellsAndCounts) {
  const nlohmann::json j = CalibrationJson(BuildCalibrationTable(TwoProfiles(), {}));
  EXPECT_EQ(j["table"], "calibration");
  EXPECT_EQ(j["profiles"], (nlohmann::json{"default", kPaperFaithful}));
  EXPECT_EQ(j["bands"].size(), 6u);
  EXPECT_EQ(j["bands"]["success_rate"]["rule"], "|here - paper| <= 0.15");
  EXPECT_EQ(j["bands"]["trajectory_cost"]["from_issue"], false);
  EXPECT_EQ(j["cells"].size(), 63u);
  const nlohmann::json& first = j["cells"][0];
  EXPECT_EQ(first["scene"], "poles");
  EXPECT_EQ(first["quantity"], "baseline_success_rate");
  EXPECT_DOUBLE_EQ(first["paper"].get<double>(), 0.9);
  EXPECT_NEAR(first["band"]["low"].get<double>(), 0.75, 1e-12);
  EXPECT_EQ(first["values"]["default"]["verdict"], "in band");
  EXPECT_EQ(first["values"][kPaperFaithful]["verdict"], "outside");
  EXPECT_EQ(j["in_band"]["default"], (nlohmann::json{{"inside", 8}, {"cells", 11}}));
  EXPECT_EQ(j["in_band"][kPaperFaithful], (nlohmann::json{{"inside", 1}, {"cells", 5}}));
  for (const auto& cell : j["cells"]) {
    if (cell["quantity"] != "position_rmse_ratio" || cell["scene"] != "poles") continue;
    EXPECT_TRUE(cell["values"][kPaperFaithful]["value"].is_null());
    EXPECT_EQ(cell["values"][kPaperFaithful]["verdict"], "n/a");
  }
}

TEST(CalibrationTableTest, NoMatchingRecordIsAnInputErrorNamingDirectoriesAndLabels) {
  std::vector<nlohmann::json> runs = {PlanningFlight("", "uniform", 0, true, 10, 1, 40),
                                      TrackingFlight("NEO dTf=0", 0, 0.2, 0.2)};
  runs[1]["scene"] = "random-4";  // the paper's tracking study has poles, forest, bricks only
  CalibrationOptions options;
  options.directories = {"out/planning", "out/tracking"};
  try {
    BuildCalibrationTable(runs, options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr("out/planning, out/tracking: no flight record"));
    EXPECT_THAT(message, HasSubstr("\"Baseline\" and \"NEO\""));
    EXPECT_THAT(message, HasSubstr("\"NEO dTf=0\" and \"NEO dTf=1\""));
    EXPECT_THAT(message, HasSubstr("the records have planners \"uniform\" and \"NEO dTf=0\""));
  }
}

TEST(CalibrationTableTest, TheFourLabelsMustDiffer) {
  CalibrationOptions options;
  options.tracking_with = "NEO";
  EXPECT_THROW(BuildCalibrationTable(TwoProfiles(), options), InputError);
}

}  // namespace
}  // namespace warmstart::reports
