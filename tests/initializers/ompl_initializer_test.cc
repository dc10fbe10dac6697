#include "initializers/ompl_initializer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/support/disc_map.h"

namespace warmstart {
namespace {

using ::testing::HasSubstr;

OmplConfig ConfigFor(const std::string& planner) {
  nlohmann::json j = {{"planner", planner}, {"time_budget_ms", 500}};
  OmplConfig config;
  ApplyJson(j, "test", &config);
  return config;
}

TEST(OmplTest, EveryListedPlannerReturnsACollisionFreePath) {
  const testing::DiscMap map({{2.5, 0.0, 0.6}, {1.2, 1.2, 0.3}, {3.8, -1.0, 0.3}});
  Observation obs;
  obs.map = &map;
  obs.start.position = Eigen::Vector3d(0, 0, 2);
  obs.target.position = Eigen::Vector3d(5, 0, 2);
  obs.seed = 5;
  for (const auto& name : OmplPlannerNames()) {
    OmplInitializer ompl(ConfigFor(name));
    const InitResult result = ompl.Initialize(obs, Deadline::Never());
    ASSERT_EQ(result.status, InitStatus::kOk) << name << ": " << result.message;
    const auto& guess = result.candidates.front();
    // The polyline start -> waypoints -> target keeps the clearance at its vertices, and the
    // guess bends around the disc on the straight line.
    for (int i = 0; i < guess.waypoints.cols(); ++i) {
      const Eigen::Vector3d p(guess.waypoints(0, i), guess.waypoints(1, i), 2);
      EXPECT_GE(map.Distance(p, nullptr), 0.5 - 1e-6) << name;
    }
    EXPECT_GT(result.metrics.at("path_length_m"), 5.0) << name;
  }
}

TEST(OmplTest, SameSeedSamePathForRRTConnect) {
  const testing::DiscMap map({{2.5, 0.0, 0.6}});
  Observation obs;
  obs.map = &map;
  obs.target.position = Eigen::Vector3d(5, 0, 0);
  obs.seed = 9;
  OmplInitializer ompl(ConfigFor("RRTConnect"));
  const InitResult a = ompl.Initialize(obs, Deadline::Never());
  const InitResult b = ompl.Initialize(obs, Deadline::Never());
  ASSERT_EQ(a.status, InitStatus::kOk);
  EXPECT_EQ(a.candidates.front().waypoints, b.candidates.front().waypoints);
}

TEST(OmplTest, ProjectionPlannersAreRefusedClearly) {
  for (const char* name : {"KPIECE1", "BKPIECE1", "LBKPIECE1", "ProjEST", "SBL"}) {
    try {
      ConfigFor(name);
      ADD_FAILURE() << name << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("does not use projections")) << name;
    }
  }
  EXPECT_THROW(ConfigFor("NoSuchPlanner"), InputError);
}

}  // namespace
}  // namespace warmstart
