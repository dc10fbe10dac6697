#include "sim/flight_config.h"

#include "common/error.h"
#include "common/json_reader.h"
#include "optimizer/config_json.h"

namespace warmstart::sim {

const EnumNames<MapRender>& MapRenderNames() {
  static const EnumNames<MapRender> names = {{MapRender::kFull, "full"},
                                             {MapRender::kStrided, "strided"}};
  return names;
}
const EnumNames<LatencyModel>& LatencyModelNames() {
  static const EnumNames<LatencyModel> names = {{LatencyModel::kMeasured, "measured"},
                                                {LatencyModel::kFixed, "fixed"}};
  return names;
}
const EnumNames<LatencyClock>& LatencyClockNames() {
  static const EnumNames<LatencyClock> names = {{LatencyClock::kWall, "wall"},
                                                {LatencyClock::kCpu, "cpu"}};
  return names;
}

const EnumNames<FlightProfile>& FlightProfileNames() {
  static const EnumNames<FlightProfile> names = {{FlightProfile::kNone, "none"},
                                                 {FlightProfile::kPaperFaithful, "paper-faithful"}};
  return names;
}
const EnumNames<EstimateModel>& EstimateModelNames() {
  static const EnumNames<EstimateModel> names = {{EstimateModel::kWhite, "white"},
                                                 {EstimateModel::kGaussMarkov, "gauss-markov"}};
  return names;
}
const EnumNames<ReferenceClock>& ReferenceClockNames() {
  static const EnumNames<ReferenceClock> names = {{ReferenceClock::kSim, "sim"},
                                                  {ReferenceClock::kTicks, "ticks"}};
  return names;
}
const EnumNames<SetpointHold>& SetpointHoldNames() {
  static const EnumNames<SetpointHold> names = {{SetpointHold::kExtrapolate, "extrapolate"},
                                                {SetpointHold::kZeroOrder, "zoh"}};
  return names;
}
const EnumNames<StartAcceleration>& StartAccelerationNames() {
  static const EnumNames<StartAcceleration> names = {{StartAcceleration::kReference, "reference"},
                                                     {StartAcceleration::kZero, "zero"}};
  return names;
}
const EnumNames<YawMode>& YawModeNames() {
  static const EnumNames<YawMode> names = {{YawMode::kVelocity, "velocity"},
                                           {YawMode::kTangent, "tangent"}};
  return names;
}
const EnumNames<TrackingMetric>& TrackingMetricNames() {
  static const EnumNames<TrackingMetric> names = {{TrackingMetric::kTruth, "truth"},
                                                  {TrackingMetric::kNode, "node"}};
  return names;
}

void ApplyProfile(FlightProfile profile, FlightConfig* config) {
  config->profile = profile;
  if (profile != FlightProfile::kPaperFaithful) return;
  config->vehicle.model = VehicleModel::kPx4Iris;
  config->estimate_model = EstimateModel::kGaussMarkov;
  // The free knobs as fitted on poles (scripts/calibrate_px4_iris.py,
  // benchmarks/paper/px4-iris-calibration.md): the estimator noise three times the assumed
  // defaults, a 30 ms actuator delay, no tick drift.
  config->gm_position_sigma_m = 0.03;
  config->gm_velocity_sigma_mps = 0.06;
  config->px4.actuator_delay_s = 0.03;
  config->reference_clock = ReferenceClock::kTicks;
  config->setpoint_hold = SetpointHold::kZeroOrder;
  config->start_acceleration = StartAcceleration::kZero;
  config->yaw_mode = YawMode::kTangent;
  config->tracking_metric = TrackingMetric::kNode;
  optimizer::ApplyPreset(optimizer::OptimizerPreset::kReference, &config->optimizer);
}

const char* ToString(LatencyModel model) { return LatencyModelNames().Name(model); }
const char* ToString(MapRender mode) { return MapRenderNames().Name(mode); }
const char* ToString(LatencyClock clock) { return LatencyClockNames().Name(clock); }

void ReadRetry(JsonObjectReader* flight, RetryPolicy* retry) {
  const nlohmann::json& value = flight->Raw("retry");
  if (value.is_string()) {
    const std::string mode = value.get<std::string>();
    if (mode == "paper") {
      *retry = RetryPolicy{};
      retry->enabled = true;
    } else if (mode == "reference") {
      *retry = ReferenceRetryPolicy();
    } else if (mode == "off") {
      retry->enabled = false;
    } else {
      flight->Fail("retry", "\"paper\", \"reference\", \"off\" or an object", value);
    }
    return;
  }
  if (!value.is_object()) {
    flight->Fail("retry", "\"paper\", \"reference\", \"off\" or an object", value);
  }
  retry->enabled = true;  // an object turns the protocol on unless it says otherwise
  ApplyJson(flight->Object("retry"), retry);
}

sensors::CameraConfig FlightConfig::DefaultFlightCamera() {
  sensors::CameraConfig camera;
  camera.num_threads = 1;
  return camera;
}

void FlightConfig::Validate() const {
  auto fail = [](const std::string& key, const std::string& expected, const nlohmann::json& got) {
    throw InputError("flight config: " + key + ": expected " + expected + ", got " + got.dump());
  };
  if (piece_count < 1) fail("flight.piece_count", "an integer >= 1", piece_count);
  if (dimension != 2 && dimension != 3) fail("flight.dimension", "2 or 3", dimension);
  if (planner_failure_limit < 1) {
    fail("flight.planner_failure_limit", "an integer >= 1", planner_failure_limit);
  }
  if (dynamics_step_s > 0.05) fail("flight.dynamics_step_s", "a step <= 0.05 s", dynamics_step_s);
  if (vehicle.min_rotor_thrust_n >= vehicle.max_rotor_thrust_n) {
    fail("vehicle.min_rotor_thrust_n", "a number < max_rotor_thrust_n", vehicle.min_rotor_thrust_n);
  }
  if (4 * vehicle.max_rotor_thrust_n <= vehicle.mass_kg * vehicle.gravity_mps2) {
    fail("vehicle.max_rotor_thrust_n", "enough thrust to hover (4 x max > m g)",
         vehicle.max_rotor_thrust_n);
  }
  if (tick_drift > 0.5) fail("flight.tick_drift", "a fraction in [0, 0.5]", tick_drift);
  if (vehicle.model == VehicleModel::kPx4Iris) {
    iris.Validate();
    px4.Validate(dynamics_step_s);
  } else if (wind.enabled) {
    fail("wind.enabled", "false with vehicle.model \"ideal\" (wind acts on the px4-iris vehicle)",
         true);
  }
  camera.Validate();
  map.Validate();
}

FlightConfig FlightConfigFromJson(const nlohmann::json& json, const std::string& source,
                                  const FlightConfig& base, const std::string& path) {
  FlightConfig c = base;
  ApplyJsonAndValidate(json, source, &c, path);
  return c;
}

nlohmann::json ToJson(const FlightConfig& c) { return WriteJson(c); }

void ApplyOverrides(const std::vector<std::string>& overrides, FlightConfig* config) {
  for (const std::string& item : overrides) {
    std::string key;
    const nlohmann::json patch =
        KeyValuePatch(item, "--set", 2, "section.key",
                      " (sections: flight, vehicle, controller, iris, px4, wind, camera, map, "
                      "optimizer)",
                      &key);
    *config = FlightConfigFromJson(patch, "--set " + key, *config);
  }
}

}  // namespace warmstart::sim
