#include "apps/builtin_initializers.h"
#include "sim/flight.h"
#include "sim/flight_record.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "planning/registry.h"
#include "worlds/scene_generator.h"

namespace warmstart::sim {
namespace {

// The flight contract holds for both vehicles: every test runs once per vehicle.model.
FlightConfig VehicleConfig(const std::string& model) {
  FlightConfig config;
  ApplyOverrides({"vehicle.model=" + model}, &config);
  return config;
}

FlightInfo Info(const std::string& planner, uint64_t run_seed = 7) {
  FlightInfo info;
  info.scene = "poles";
  info.world_seed = 1;
  info.run_seed = run_seed;
  info.planner = planner;
  return info;
}

class FlightTest : public ::testing::TestWithParam<std::string> {
 protected:
  FlightTest() { RegisterBuiltinInitializers(&registry_); }
  // A cheaper map input for the tests that are not about the default pipeline.
  FlightConfig FastConfig() const {
    FlightConfig config = VehicleConfig(GetParam());
    ApplyOverrides({"map.pixel_stride=4"}, &config);
    return config;
  }
  InitializerRegistry registry_;
  const worlds::World poles_ = worlds::GenerateScene("poles", 1);
};

TEST_P(FlightTest, UniformFliesPolesToTheGoal) {
  // The defaults: 640x480 at 15 Hz, full map updates.
  const FlightConfig config = VehicleConfig(GetParam());
  const FlightResult r = Fly(poles_, registry_, Info("uniform"), config);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.failure, FailureReason::kNone);
  EXPECT_LE((r.final_position_m - poles_.goal).head<2>().norm(), config.goal_tolerance_m);
  EXPECT_GT(r.flight_time_s, 25.0);
  EXPECT_LT(r.flight_time_s, 50.0);
  EXPECT_GT(r.replans, 20);
  EXPECT_GT(r.path_length_m, 29.0);
  EXPECT_GE(r.trajectory_cost, r.path_length_m);
  EXPECT_GT(r.min_clearance_m, config.vehicle_radius_m);
  EXPECT_GT(r.mean_iterations, 0.0);
  EXPECT_LT(r.tracking_rmse_position_m, 0.1);
  EXPECT_TRUE(r.late_splices.empty());
  EXPECT_GT(r.timing.rendering_ms, 0.0);
  EXPECT_GT(r.timing.mapping_ms, 0.0);
  // Replans every dT_r from t = 0.
  for (size_t i = 0; i < r.replan_log.size(); ++i) {
    EXPECT_NEAR(r.replan_log[i].sim_time_s, static_cast<double>(i), 1e-6);
  }
}

TEST_P(FlightTest, SameSeedsGiveIdenticalRecordsApartFromWallClock) {
  const FlightConfig config = FastConfig();
  const FlightInfo info = Info("multistart");
  const nlohmann::json a = FlightRecordToJson(Fly(poles_, registry_, info, config), info, config);
  const nlohmann::json b = FlightRecordToJson(Fly(poles_, registry_, info, config), info, config);
  EXPECT_EQ(WithoutWallClockFields(a), WithoutWallClockFields(b));
  EXPECT_TRUE(a["success"].get<bool>());
}

TEST_P(FlightTest, FixedLatencyGivesIdenticalRecordsEvenWithLateSplices) {
  FlightConfig config = FastConfig();
  ApplyOverrides({"flight.latency_model=fixed", "flight.fixed_latency_s=1.2",
                  "flight.position_noise_stddev_m=0.01", "camera.noise_stddev_per_m2=0.002"},
                 &config);
  const FlightInfo info = Info("uniform", 11);
  const FlightResult first = Fly(poles_, registry_, info, config);
  const nlohmann::json a = FlightRecordToJson(first, info, config);
  const nlohmann::json b = FlightRecordToJson(Fly(poles_, registry_, info, config), info, config);
  EXPECT_FALSE(first.late_splices.empty());
  const nlohmann::json sa = WithoutWallClockFields(a), sb = WithoutWallClockFields(b);
  EXPECT_EQ(sa, sb);
  EXPECT_TRUE(sa["replan_log"][0].contains("latency_s"));  // kept under the fixed model
  // A different run seed changes the noise and so the flight.
  const FlightInfo other = Info("uniform", 12);
  const nlohmann::json c = FlightRecordToJson(Fly(poles_, registry_, other, config), other, config);
  EXPECT_NE(WithoutWallClockFields(c)["tracking_rmse_position_m"], sa["tracking_rmse_position_m"]);
}

TEST_P(FlightTest, ZeroLatencySplicesAreC2) {
  FlightConfig config = FastConfig();
  ApplyOverrides({"flight.latency_model=fixed", "flight.fixed_latency_s=0"}, &config);
  const FlightResult r = Fly(poles_, registry_, Info("uniform"), config);
  EXPECT_TRUE(r.success) << r.message;
  int accepted = 0;
  for (const auto& replan : r.replan_log) {
    if (!replan.accepted) continue;
    ++accepted;
    EXPECT_FALSE(replan.late_splice);
    EXPECT_NEAR(replan.activation_s, replan.sim_time_s + config.foresight_s, 1e-12);
    EXPECT_LT(replan.jump_position_m, 1e-6) << "replan " << replan.index;
    EXPECT_LT(replan.jump_velocity_mps, 1e-6) << "replan " << replan.index;
    EXPECT_LT(replan.jump_acceleration_mps2, 1e-5) << "replan " << replan.index;
  }
  EXPECT_GT(accepted, 20);
}

TEST_P(FlightTest, LatencyBeyondForesightSplicesLateAndIsRecorded) {
  FlightConfig config = FastConfig();
  ApplyOverrides({"flight.injected_delay_s=1.4", "flight.latency_scale=0"}, &config);
  const FlightResult r = Fly(poles_, registry_, Info("uniform"), config);
  int accepted = 0;
  for (const auto& replan : r.replan_log) {
    EXPECT_NEAR(replan.latency_s, 1.4, 1e-12);
    if (replan.accepted) {
      ++accepted;
      EXPECT_TRUE(replan.late_splice);
      EXPECT_NEAR(replan.activation_s, replan.sim_time_s + 1.4, 1e-12);
    }
  }
  EXPECT_GT(accepted, 5);
  EXPECT_EQ(static_cast<int>(r.late_splices.size()), accepted);
  // The planner is busy for the latency: replans start 1.4 s apart (> dT_r).
  for (size_t i = 1; i < r.replan_log.size(); ++i) {
    EXPECT_NEAR(r.replan_log[i].sim_time_s - r.replan_log[i - 1].sim_time_s, 1.4, 0.0021);
  }
  // The very first late splice leaves the start hover: the jump is where the new trajectory is
  // 0.4 s after its start.
  ASSERT_FALSE(r.late_splices.empty());
  EXPECT_GT(r.late_splices.front().jump_position_m, 0.0);
}

TEST_P(FlightTest, ClosedBoxEndsAsPlannerFailureOrTimeout) {
  worlds::World box;
  box.name = "closed-box";
  box.start = Eigen::Vector3d(0, 0, 2);
  box.goal = Eigen::Vector3d(30, 0, 2);
  box.bounds = {Eigen::Vector3d(-5, -12, 0), Eigen::Vector3d(35, 12, 6)};
  auto wall = [](double x, double y, double sx, double sy) {
    worlds::BoxObstacle b;
    b.center = Eigen::Vector3d(x, y, 2.5);
    b.size = Eigen::Vector3d(sx, sy, 5.0);
    return worlds::Obstacle(b);
  };
  box.obstacles = {wall(3, 0, 0.4, 6.4), wall(-3, 0, 0.4, 6.4), wall(0, 3, 6.4, 0.4),
                   wall(0, -3, 6.4, 0.4)};
  FlightConfig config = FastConfig();
  config.timeout_s = 20;
  for (const char* planner : {"uniform", "astar"}) {
    const FlightResult r = Fly(box, registry_, Info(planner), config);
    EXPECT_FALSE(r.success) << planner;
    EXPECT_TRUE(r.failure == FailureReason::kPlannerFailure || r.failure == FailureReason::kTimeout)
        << planner << ": " << ToString(r.failure) << " " << r.message;
    EXPECT_LE(r.flight_time_s, config.timeout_s + 0.01);
  }
}

// An initializer that always throws: the planner falls back, the flight goes on.
class ThrowingInitializer : public Initializer {
 public:
  InitResult Initialize(const Observation&, const Deadline&) const override {
    throw std::runtime_error("boom");
  }
};

TEST_P(FlightTest, ExceptionsBecomeRecordedFailures) {
  FlightConfig config = FastConfig();
  config.timeout_s = 3;
  const Planner throwing("throwing", std::make_unique<ThrowingInitializer>(),
                         optimizer::MincoOptimizer(config.optimizer));
  const FlightResult survived = RunFlight(poles_, throwing, config, 1);
  ASSERT_FALSE(survived.replan_log.empty());
  EXPECT_TRUE(survived.replan_log.front().fell_back);
  EXPECT_EQ(survived.replan_log.front().init_message, "boom");
  EXPECT_EQ(survived.failure, FailureReason::kTimeout);

  FlightConfig broken = config;
  broken.map.resolution_m = -1;  // bypasses the JSON checks; the map throws inside the flight
  const FlightResult failed = RunFlight(poles_, throwing, broken, 1);
  EXPECT_FALSE(failed.success);
  EXPECT_EQ(failed.failure, FailureReason::kError);
  EXPECT_THAT(failed.message, ::testing::HasSubstr("resolution"));
}

TEST_P(FlightTest, PlannerFailureAfterTheConfiguredNumberOfRejectedPlans) {
  FlightConfig config = FastConfig();
  config.accept_min_clearance_m = 100.0;  // nothing is acceptable
  config.planner_failure_limit = 3;
  const FlightResult r = Fly(poles_, registry_, Info("uniform"), config);
  EXPECT_EQ(r.failure, FailureReason::kPlannerFailure);
  EXPECT_EQ(r.replans, 3);
  EXPECT_EQ(r.failed_replans, 3);
  for (const auto& replan : r.replan_log) EXPECT_EQ(replan.reject_reason, "map_clearance");
  // Failed replans keep the reference: the vehicle still hovers at the start.
  EXPECT_LT((r.final_position_m - poles_.start).norm(), 0.05);
}

TEST_P(FlightTest, CollisionWithTheTrueWorldEndsTheFlight) {
  // A pole the planner cannot know about in time: with no map (range 0.1 m) it flies straight.
  worlds::World world = poles_;
  world.obstacles.clear();
  worlds::CylinderObstacle pole;
  pole.center = Eigen::Vector3d(4, 0, 2.5);
  pole.radius = 0.5;
  pole.height = 5;
  world.obstacles.push_back(pole);
  FlightConfig config = FastConfig();
  config.map.max_range_m = 0.2;
  config.camera.max_range_m = 0.3;
  const FlightResult r = Fly(world, registry_, Info("uniform"), config);
  EXPECT_EQ(r.failure, FailureReason::kCollision) << r.message;
  EXPECT_NEAR(r.final_position_m.x(), 4 - 0.5 - config.vehicle_radius_m, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, FlightTest, ::testing::Values("ideal", "px4-iris"),
                         [](const auto& info) {
                           return info.param == "ideal" ? std::string("Ideal")
                                                        : std::string("Px4Iris");
                         });

}  // namespace
}  // namespace warmstart::sim
