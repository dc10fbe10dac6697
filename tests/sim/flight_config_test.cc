#include "sim/flight_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "tests/support/error_of.h"

namespace warmstart::sim {
namespace {

using ::testing::HasSubstr;

using testing::ErrorOf;

TEST(FlightConfigTest, DefaultsAreThePapersParameters) {
  const FlightConfig c;
  EXPECT_DOUBLE_EQ(c.replan_interval_s, 1.0);
  EXPECT_DOUBLE_EQ(c.foresight_s, 1.0);
  EXPECT_DOUBLE_EQ(c.goal_tolerance_m, 0.2);
  EXPECT_DOUBLE_EQ(c.local_target.distance_m, 5.0);
  EXPECT_DOUBLE_EQ(c.local_target.min_clearance_m, 0.5);
  EXPECT_DOUBLE_EQ(c.local_target.speed_fraction, 0.8);
  EXPECT_EQ(c.camera.width_px, 640);
  EXPECT_EQ(c.camera.height_px, 480);
  EXPECT_DOUBLE_EQ(c.camera.horizontal_fov_deg, 87.0);
  EXPECT_DOUBLE_EQ(c.camera.vertical_fov_deg, 58.0);
  EXPECT_EQ(c.camera.num_threads, 1);
  EXPECT_DOUBLE_EQ(c.map.max_range_m, 6.0);
  EXPECT_DOUBLE_EQ(c.camera_rate_hz, 15.0);
  EXPECT_DOUBLE_EQ(c.control_rate_hz, 60.0);
  EXPECT_DOUBLE_EQ(c.dynamics_step_s, 0.002);
  EXPECT_DOUBLE_EQ(c.vehicle.mass_kg, 1.5);
  EXPECT_EQ(c.planner_failure_limit, 5);
  EXPECT_DOUBLE_EQ(c.timeout_s, 60.0);
  EXPECT_DOUBLE_EQ(c.vehicle_radius_m, 0.25);
  EXPECT_NO_THROW(c.Validate());
}

TEST(FlightConfigTest, JsonRoundTripIsTheIdentity) {
  FlightConfig c;
  c.replan_interval_s = 0.5;
  c.latency_model = LatencyModel::kFixed;
  c.fixed_latency_s = 0.3;
  c.vehicle.mass_kg = 2.0;
  c.controller.max_tilt_deg = 25;
  c.camera.width_px = 320;
  c.map.unknown_policy = mapping::UnknownPolicy::kOccupied;
  c.optimizer.solver.max_iterations = 42;
  const nlohmann::json json = ToJson(c);
  const FlightConfig back = FlightConfigFromJson(json, "test");
  EXPECT_EQ(ToJson(back), json);
  EXPECT_EQ(json["flight"]["latency_model"], "fixed");
  EXPECT_EQ(json["map"]["unknown_policy"], "occupied");
  EXPECT_EQ(json["optimizer"]["max_iterations"], 42);
}

TEST(FlightConfigTest, OverridesUseDottedKeysAndJsonValues) {
  FlightConfig c;
  ApplyOverrides({"flight.replan_interval_s=0.5", "optimizer.max_iterations=50",
                  "map.unknown_policy=occupied", "flight.latency_model=\"fixed\"",
                  "vehicle.inertia_kgm2=[0.03,0.03,0.06]", "controller.drag_feedforward=false"},
                 &c);
  EXPECT_DOUBLE_EQ(c.replan_interval_s, 0.5);
  EXPECT_EQ(c.optimizer.solver.max_iterations, 50);
  EXPECT_EQ(c.map.unknown_policy, mapping::UnknownPolicy::kOccupied);
  EXPECT_EQ(c.latency_model, LatencyModel::kFixed);
  EXPECT_DOUBLE_EQ(c.vehicle.inertia_kgm2.z(), 0.06);
  EXPECT_FALSE(c.controller.drag_feedforward);
  // Untouched fields keep their values.
  EXPECT_DOUBLE_EQ(c.foresight_s, 1.0);
  EXPECT_EQ(c.map.pixel_stride, 2);
}

// The known keys of --set's error are every key of the section, also those read only when given
// ("retry", "profile", the optimizer's "preset"), and the near miss leads.
TEST(FlightConfigTest, UnknownKeyListsEveryKeyOfTheSectionAndTheNearMiss) {
  FlightConfig c;
  const std::string flight = ErrorOf([&] { ApplyOverrides({"flight.retri=paper"}, &c); });
  EXPECT_THAT(flight, HasSubstr("--set flight.retri: flight.retri: unknown key, did you mean "
                                "\"retry\"? (known keys: accept_max_speed_ratio,"));
  EXPECT_THAT(flight, HasSubstr(" profile,"));
  EXPECT_THAT(flight, HasSubstr(" retry,"));
  const std::string optimizer = ErrorOf([&] { ApplyOverrides({"optimizer.prest=fast"}, &c); });
  EXPECT_THAT(optimizer,
              HasSubstr("optimizer.prest: unknown key, did you mean \"preset\" or \"past\"?"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"vehicel.mass_kg=1"}, &c); }),
              HasSubstr("vehicel: unknown key, did you mean \"vehicle\"? (known keys: camera, "
                        "controller, flight, iris, map, optimizer, px4, vehicle, wind)"));
}

TEST(FlightConfigTest, UnknownAndMalformedKeysNameTheKey) {
  FlightConfig c;
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.replan_intervall_s=1"}, &c); }),
              HasSubstr("replan_intervall_s"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.replan_intervall_s=1"}, &c); }),
              HasSubstr("unknown key"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"wings.span_m=1"}, &c); }), HasSubstr("wings"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"map.colour=red"}, &c); }), HasSubstr("colour"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"optimizer.max_iteration=5"}, &c); }),
              HasSubstr("max_iteration"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"replan_interval_s=1"}, &c); }),
              HasSubstr("section.key"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.timeout_s"}, &c); }),
              HasSubstr("section.key=value"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.timeout_s=-3"}, &c); }),
              HasSubstr("flight.timeout_s: expected a number > 0, got -3"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.latency_model=fast"}, &c); }),
              HasSubstr("latency_model"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.dimension=4"}, &c); }),
              HasSubstr("flight.dimension: expected 2 or 3"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"vehicle.max_rotor_thrust_n=3"}, &c); }),
              HasSubstr("enough thrust to hover"));
  // A failed override leaves the config as it was.
  EXPECT_DOUBLE_EQ(c.timeout_s, 60.0);
}

TEST(FlightConfigTest, RetryProtocolIsPaperReferenceOffOrAnObject) {
  EXPECT_FALSE(FlightConfig{}.retry.enabled);  // one solve per replan unless a config says so
  FlightConfig c;
  ApplyOverrides({"flight.retry=paper"}, &c);
  EXPECT_TRUE(c.retry.enabled);
  EXPECT_EQ(c.retry.attempts, 5);
  EXPECT_DOUBLE_EQ(c.retry.sigma_m, 0.5);
  EXPECT_DOUBLE_EQ(c.retry.collision_cost_tol, 10.0);
  ApplyOverrides({"flight.retry=reference"}, &c);  // the reference's launch config: tolerance 5
  EXPECT_TRUE(c.retry.enabled);
  EXPECT_EQ(c.retry.attempts, 5);
  EXPECT_DOUBLE_EQ(c.retry.sigma_m, 0.5);
  EXPECT_DOUBLE_EQ(c.retry.collision_cost_tol, 5.0);
  ApplyOverrides({"flight.retry=off"}, &c);
  EXPECT_FALSE(c.retry.enabled);
  ApplyOverrides({R"(flight.retry={"attempts": 3, "sigma_m": 0.2})"}, &c);
  EXPECT_TRUE(c.retry.enabled);
  EXPECT_EQ(c.retry.attempts, 3);
  EXPECT_DOUBLE_EQ(c.retry.sigma_m, 0.2);
  EXPECT_EQ(FlightConfigFromJson(ToJson(c), "t").retry.attempts, 3);
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.retry=sometimes"}, &c); }),
              HasSubstr("flight.retry: expected \"paper\", \"reference\", \"off\" or an object"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({R"(flight.retry={"attempts": 0})"}, &c); }),
              HasSubstr("flight.retry.attempts: expected an integer >= 1"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({R"(flight.retry={"sigma": 1})"}, &c); }),
              HasSubstr("sigma"));
}

TEST(FlightConfigTest, FileLevelUnknownSectionIsAnError) {
  const nlohmann::json json = {{"flight", {{"timeout_s", 10}}},
                               {"sensor", nlohmann::json::object()}};
  EXPECT_THAT(ErrorOf([&] { FlightConfigFromJson(json, "f.json"); }),
              HasSubstr("f.json: sensor: unknown key"));
  const FlightConfig ok = FlightConfigFromJson({{"flight", {{"timeout_s", 10}}}}, "f.json");
  EXPECT_DOUBLE_EQ(ok.timeout_s, 10.0);
}

TEST(FlightConfigTest, IdealConfigsWriteNoneOfThePx4IrisKeys) {
  // Records and run keys of flights from before the px4-iris vehicle stay the same.
  const nlohmann::json json = ToJson(FlightConfig{});
  EXPECT_FALSE(json.contains("iris"));
  EXPECT_FALSE(json.contains("px4"));
  EXPECT_FALSE(json.contains("wind"));
  EXPECT_FALSE(json["vehicle"].contains("model"));
  for (const char* key : {"profile", "estimate_model", "reference_clock", "setpoint_hold",
                          "start_acceleration", "yaw_mode", "tracking_metric", "tick_drift"}) {
    EXPECT_FALSE(json["flight"].contains(key)) << key;
  }
}

TEST(FlightConfigTest, VehicleModelIsSettableAndWritesItsSections) {
  FlightConfig c;
  ApplyOverrides({"vehicle.model=px4-iris", "px4.mpc_xy_p=0.8", "iris.mass_kg=1.6"}, &c);
  EXPECT_EQ(c.vehicle.model, VehicleModel::kPx4Iris);
  EXPECT_DOUBLE_EQ(c.px4.mpc_xy_p, 0.8);
  const nlohmann::json json = ToJson(c);
  EXPECT_EQ(json["vehicle"]["model"], "px4-iris");
  EXPECT_DOUBLE_EQ(json["px4"]["mpc_xy_p"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(json["iris"]["mass_kg"].get<double>(), 1.6);
  EXPECT_EQ(ToJson(FlightConfigFromJson(json, "t")), json);
  EXPECT_NO_THROW(c.Validate());
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"vehicle.model=px4"}, &c); }),
              HasSubstr("vehicle.model: expected one of \"ideal\", \"px4-iris\""));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"px4.mpc_xy_gain=1"}, &c); }),
              HasSubstr("px4.mpc_xy_gain: unknown key"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"px4.mpc_thr_min=1.5"}, &c); }),
              HasSubstr("px4.mpc_thr_min: expected a number < mpc_thr_max"));
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"iris.max_rotor_speed_radps=400"}, &c); }),
              HasSubstr("iris.max_rotor_speed_radps: expected enough thrust to hover"));
  FlightConfig ideal;
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"wind.enabled=true"}, &ideal); }),
              HasSubstr("wind.enabled: expected false with vehicle.model \"ideal\""));
}

TEST(FlightConfigTest, PaperFaithfulProfileSetsItsFieldsAndKeysBesideItOverride) {
  FlightConfig c;
  ApplyOverrides({"flight.profile=paper-faithful"}, &c);
  EXPECT_EQ(c.profile, FlightProfile::kPaperFaithful);
  EXPECT_EQ(c.vehicle.model, VehicleModel::kPx4Iris);
  EXPECT_EQ(c.estimate_model, EstimateModel::kGaussMarkov);
  EXPECT_EQ(c.reference_clock, ReferenceClock::kTicks);
  EXPECT_EQ(c.setpoint_hold, SetpointHold::kZeroOrder);
  EXPECT_EQ(c.start_acceleration, StartAcceleration::kZero);
  EXPECT_EQ(c.yaw_mode, YawMode::kTangent);
  EXPECT_EQ(c.tracking_metric, TrackingMetric::kNode);
  EXPECT_EQ(c.optimizer.preset, optimizer::OptimizerPreset::kReference);
  EXPECT_EQ(c.optimizer.solver.algorithm, optimizer::SolverAlgorithm::kScipyLbfgsb);
  EXPECT_NO_THROW(c.Validate());

  // Keys beside the profile override it, in a file as in a sweep's flight object, and a key
  // set back to its default beside a profile reads back as written.
  const nlohmann::json file = {
      {"flight", {{"profile", "paper-faithful"}, {"setpoint_hold", "extrapolate"},
                  {"gm_position_sigma_m", 0.05}}},
      {"vehicle", {{"model", "ideal"}}},
      {"optimizer", {{"max_iterations", 77}}}};
  const FlightConfig mixed = FlightConfigFromJson(file, "f.json");
  EXPECT_EQ(mixed.setpoint_hold, SetpointHold::kExtrapolate);
  EXPECT_DOUBLE_EQ(mixed.gm_position_sigma_m, 0.05);
  EXPECT_EQ(mixed.vehicle.model, VehicleModel::kIdeal);
  EXPECT_EQ(mixed.optimizer.solver.max_iterations, 77);
  EXPECT_EQ(mixed.tracking_metric, TrackingMetric::kNode);
  const nlohmann::json written = ToJson(mixed);
  EXPECT_EQ(written["flight"]["profile"], "paper-faithful");
  EXPECT_EQ(written["flight"]["setpoint_hold"], "extrapolate");
  EXPECT_EQ(ToJson(FlightConfigFromJson(written, "t")), written);
  // The optimizer's preset set back to the default beside the profile reads back as written.
  FlightConfig default_solver = c;
  ApplyOverrides({"optimizer.preset=default"}, &default_solver);
  EXPECT_EQ(default_solver.optimizer.solver.algorithm, optimizer::SolverAlgorithm::kLbfgspp);
  const nlohmann::json default_solver_json = ToJson(default_solver);
  EXPECT_EQ(default_solver_json["optimizer"]["preset"], "default");
  EXPECT_EQ(ToJson(FlightConfigFromJson(default_solver_json, "t")), default_solver_json);
  // Settings of the px4-iris sections survive a write on the ideal vehicle too.
  FlightConfig ideal;
  ApplyOverrides({"iris.mass_kg=2", "px4.mpc_xy_p=0.5"}, &ideal);
  const nlohmann::json ideal_json = ToJson(ideal);
  EXPECT_DOUBLE_EQ(ideal_json["iris"]["mass_kg"].get<double>(), 2.0);
  EXPECT_EQ(ToJson(FlightConfigFromJson(ideal_json, "t")), ideal_json);
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"flight.profile=faithful"}, &c); }),
              HasSubstr("flight.profile: expected one of \"none\", \"paper-faithful\""));
}

TEST(FlightConfigTest, CameraRulesAreTheCamerasOwn) {
  FlightConfig c;
  c.camera.horizontal_fov_deg = 180;  // Serialize accepts any number > 0; the camera does not
  EXPECT_THAT(ErrorOf([&] { c.Validate(); }),
              HasSubstr("camera config: horizontal_fov_deg: expected a number in (0, 180)"));
  FlightConfig d;
  EXPECT_THAT(ErrorOf([&] { ApplyOverrides({"camera.width_px=0"}, &d); }),
              HasSubstr("camera.width_px: expected an integer >= 1, got 0"));
}

}  // namespace
}  // namespace warmstart::sim
