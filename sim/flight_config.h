#pragma once

// Configuration of one simulated flight: plain structs with defaults (the paper's parameters)
// and one line of documentation per field. JSON form (every section and key optional, unknown
// keys are InputErrors):
//   {"flight": {<FlightConfig scalar fields>}, "vehicle": {...}, "controller": {...},
//    "camera": {...}, "map": {<MappingConfig>}, "optimizer": {<OptimizerConfig overrides>}}
// Command-line overrides use dotted keys, "section.field=value", e.g.
//   flight.replan_interval_s=0.5  optimizer.max_iterations=50  map.unknown_policy=occupied
// with the value parsed as JSON, or taken as a string when it is not valid JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "mapping/mapping_config.h"
#include "optimizer/optimizer.h"
#include "planning/planner.h"
#include "sensors/depth_camera.h"
#include "sim/controller.h"
#include "sim/dryden_wind.h"
#include "sim/iris_plant.h"
#include "sim/local_target.h"
#include "sim/px4_cascade.h"
#include "sim/quadrotor.h"

namespace warmstart::sim {

enum class LatencyModel {
  kMeasured,  // "measured": measured planning time x latency_scale + injected_delay_s
  kFixed,     // "fixed": fixed_latency_s, whatever the planner took (deterministic runs)
};
enum class LatencyClock {
  kWall,  // "wall": the planner's wall-clock time
  kCpu,   // "cpu": the planner's thread CPU time
};
// What is rendered for the map at camera_rate_hz.
enum class MapRender {
  kFull,     // "full": the camera image (camera.*), integrated with map.pixel_stride
  kStrided,  // "strided": only the map's pixel grid: an image of ceil(W / s) x ceil(H / s)
             // pixels (s = map.pixel_stride) with the camera's field of view, integrated at
             // stride 1 (pixel centres shift by (s - 1) / 2 full pixels); the full camera image
             // is rendered at each replan for the Observation. Same ray density, ~s^2 fewer
             // rays traced.
};
// Named bundles of settings across sections: "flight": {"profile": "paper-faithful"} sets every
// field the profile names, and keys given next to it (or after it) override it.
enum class FlightProfile {
  kNone,           // "none": each key at its own default
  kPaperFaithful,  // "paper-faithful": the paper's simulation as far as it is modelled: the
                   // px4-iris vehicle, the Gauss-Markov estimator at 30 Hz (its noise and the
                   // actuator delay fitted on poles: 3 cm, 6 cm/s, 30 ms; docs/sim.md), the
                   // reference node's habits (60 Hz tick clock, held set-points, tangent yaw,
                   // zero start acceleration, its tracking metric) and the optimizer preset
                   // "reference"
};
// What the controller and planner see of the vehicle's position and velocity.
enum class EstimateModel {
  kWhite,        // "white": truth plus white noise (position/velocity_noise_stddev_*), no lag
  kGaussMarkov,  // "gauss-markov": sim/state_estimator.h (gm_* keys, estimate_rate_hz, delay)
};
// The clock the reference trajectory is read on.
enum class ReferenceClock {
  kSim,    // "sim": sim time
  kTicks,  // "ticks": the node's tick counter: n / control_rate_hz after n set-points, each tick
           // advancing (1 - tick_drift) of a period (late or lost ticks, on average)
};
enum class SetpointHold {
  kExtrapolate,  // "extrapolate": between set-points the controller extrapolates the last one
  kZeroOrder,    // "zoh": it holds it (PX4 offboard)
};
enum class StartAcceleration {
  kReference,  // "reference": a replan starts from the reference's full state (a C2 splice)
  kZero,       // "zero": from its position and velocity with zero acceleration (the node's)
};
enum class YawMode {
  kVelocity,  // "velocity": along the reference velocity (held below yaw_hold_speed_mps)
  kTangent,   // "tangent": along the step between consecutive set-points (the node's)
};
enum class TrackingMetric {
  kTruth,  // "truth": 3-D error of the true state against the reference at sim time
  kNode,   // "node": x-y error of the node's latest estimate against the set-point being sent
};
const EnumNames<FlightProfile>& FlightProfileNames();
const EnumNames<EstimateModel>& EstimateModelNames();
const EnumNames<ReferenceClock>& ReferenceClockNames();
const EnumNames<SetpointHold>& SetpointHoldNames();
const EnumNames<StartAcceleration>& StartAccelerationNames();
const EnumNames<YawMode>& YawModeNames();
const EnumNames<TrackingMetric>& TrackingMetricNames();

// `section` as it serializes itself, except that its enum key `key`, which it writes only away
// from `default_value`, is also written at the default when `always`: under a profile, which may
// set another value, the key must read back as written.
template <class Section, class E>
auto WithKeyWrittenWhen(bool always, const char* key, E* value, E default_value,
                        const EnumNames<E>& names, Section* section) {
  return FieldGroup([always, key, value, default_value, &names, section](auto* a) {
    using Archive = std::remove_pointer_t<decltype(a)>;
    if constexpr (!Archive::kReading) {
      if (always && *value == default_value) a->Visit(key, value, names);
    }
    section->Serialize(a);
  });
}

struct FlightConfig;
// Sets every field `profile` covers, over what `config` holds.
void ApplyProfile(FlightProfile profile, FlightConfig* config);

const char* ToString(MapRender mode);
const char* ToString(LatencyModel model);
const char* ToString(LatencyClock clock);
const EnumNames<MapRender>& MapRenderNames();
const EnumNames<LatencyModel>& LatencyModelNames();
const EnumNames<LatencyClock>& LatencyClockNames();

// flight.retry: "paper", "off" or an object of RetryPolicy's fields (`enabled` defaults to true).
void ReadRetry(JsonObjectReader* flight, RetryPolicy* retry);

struct FlightConfig {
  // --- "flight" section ---
  double replan_interval_s = 1.0;  // dT_r: time between replanning starts
  double foresight_s = 1.0;        // dT_f: a plan started at t_x takes over at t_x + dT_f
  double camera_rate_hz = 15.0;    // depth frames rendered (and integrated) per second
  MapRender map_render = MapRender::kStrided;  // which pixels are rendered for the map
  double control_rate_hz = 60.0;   // set-points sent to the tracking controller per second
  double dynamics_step_s = 0.002;  // fixed RK4 step of the vehicle dynamics
  double timeout_s = 60.0;         // sim time after which a flight fails with "timeout"
  double vehicle_radius_m = 0.25;  // collision sphere against the true world
  double goal_tolerance_m = 0.2;   // success: horizontal distance to the goal at most this
  LocalTargetConfig local_target;  // keys local_target_distance_m, local_target_clearance_m,
                                   // local_target_shift_step_m, local_target_max_shift_m,
                                   // target_speed_fraction
  int piece_count = 3;             // M, pieces per planned trajectory
  int dimension = 2;               // D, 2 (plane at the start altitude) or 3
  LatencyModel latency_model = LatencyModel::kMeasured;  // see LatencyModel
  LatencyClock latency_clock = LatencyClock::kWall;      // which measured time counts
  double latency_scale = 1.0;              // measured time multiplier (a slower onboard computer)
  double injected_delay_s = 0.0;           // added to the measured latency
  double fixed_latency_s = 0.0;            // the latency of the fixed model
  int planner_failure_limit = 5;           // consecutive failed replans that end a flight
  double accept_min_clearance_m = 0.25;    // a plan whose map clearance (sampled every 0.05 s)
                                           // drops below this is rejected as a failed replan
                                           // (default: the vehicle radius)
  double accept_max_speed_ratio = 0.0;     // > 0: a plan whose peak speed (or acceleration, when
                                           // limited) exceeds this times the optimizer's limit is
                                           // rejected as "limits"; 0: no such check (the paper's
                                           // protocol, and the default of flights)
  double init_budget_ms = 0.0;             // initializer deadline in wall ms (0: none; > 0 makes
                                           // flights depend on the machine's speed)
  double position_noise_stddev_m = 0.0;    // Gaussian noise on the estimated position
  double velocity_noise_stddev_mps = 0.0;  // Gaussian noise on the estimated velocity
  double yaw_hold_speed_mps = 0.1;         // below this reference speed the yaw set-point is held
  double sample_interval_s = 0.1;          // metric and trace sampling period
  double quality_safe_distance_m = 0.7;    // flight-quality metric: clearance penalty threshold
  double quality_obstacle_weight = 100.0;  // flight-quality metric: clearance penalty weight
  // Key "retry": the reference planner's retry protocol (RetryPolicy), for every planner.
  // "paper" turns it on with the paper's values (5 attempts, sigma 0.5 m, tolerance 10), "off"
  // turns it off, an object sets {"enabled", "attempts", "sigma_m", "collision_cost_tol"}.
  RetryPolicy retry;
  // Key "profile": see FlightProfile; read first, so that the keys beside it override it.
  FlightProfile profile = FlightProfile::kNone;
  // The estimator and the reference node's habits (FlightProfile::kPaperFaithful sets them).
  EstimateModel estimate_model = EstimateModel::kWhite;
  double gm_position_sigma_m = 0.01;    // gauss-markov: stationary position error per axis
  double gm_velocity_sigma_mps = 0.02;  // gauss-markov: stationary velocity error per axis
  double gm_time_constant_s = 1.0;      // gauss-markov: correlation time of both errors
  double estimate_rate_hz = 30.0;       // gauss-markov: the node's odometry rate
  double estimate_delay_s = 0.0;        // gauss-markov: the node's odometry delay
  ReferenceClock reference_clock = ReferenceClock::kSim;
  double tick_drift = 0.0;  // ticks clock: fraction of a period lost per tick, in [0, 0.5]
  SetpointHold setpoint_hold = SetpointHold::kExtrapolate;
  StartAcceleration start_acceleration = StartAcceleration::kReference;
  YawMode yaw_mode = YawMode::kVelocity;
  TrackingMetric tracking_metric = TrackingMetric::kTruth;

  // --- other sections ---
  VehicleParams vehicle;                                 // "vehicle"
  ControllerGains controller;                            // "controller" (ideal vehicle)
  IrisParams iris;                                       // "iris" (px4-iris vehicle)
  Px4Params px4;                                         // "px4" (px4-iris vehicle)
  WindConfig wind;                                       // "wind" (px4-iris vehicle)
  sensors::CameraConfig camera = DefaultFlightCamera();  // "camera" (mount: body x, fixed)
  mapping::MappingConfig map;                            // "map"
  optimizer::OptimizerConfig optimizer;                  // "optimizer"

  template <class Archive>
  void Serialize(Archive* a) {
    auto flight = FieldGroup([this](auto* f) { SerializeFlightSection(f); });
    a->Visit("flight", &flight);
    const bool under_profile = profile != FlightProfile::kNone;
    auto vehicle_section = WithKeyWrittenWhen(under_profile, "model", &vehicle.model,
                                              VehicleModel::kIdeal, VehicleModelNames(), &vehicle);
    a->Visit("vehicle", &vehicle_section);
    a->Visit("controller", &controller);
    // Written only for the vehicle that reads them, under a profile, or when set away from their
    // defaults, so that configs (and run keys) of ideal flights are unchanged.
    const bool px4_iris = vehicle.model == VehicleModel::kPx4Iris || under_profile;
    if (Archive::kReading || px4_iris || !IsDefault(iris)) a->Visit("iris", &iris);
    if (Archive::kReading || px4_iris || !IsDefault(px4)) a->Visit("px4", &px4);
    if (Archive::kReading || wind.enabled || !IsDefault(wind)) a->Visit("wind", &wind);
    a->Visit("camera", &camera);
    a->Visit("map", &map);
    auto optimizer_section = WithKeyWrittenWhen(
        under_profile, "preset", &optimizer.preset, optimizer::OptimizerPreset::kDefault,
        optimizer::OptimizerPresetNames(), &optimizer);
    a->Visit("optimizer", &optimizer_section);
  }
  template <class Archive>
  void SerializeFlightSection(Archive* a);
  // The two runs of "flight" keys SerializeFlightSection visits, in its order: the keys of the
  // loop, planning and metrics, and then the estimator and habit keys (written only away from
  // their defaults, or under a profile).
  template <class Archive>
  void SerializeFlightLoopKeys(Archive* a);
  template <class Archive>
  void SerializeFlightHabitKeys(Archive* a);

  // The paper's camera with one render thread (sweeps run flights in parallel).
  static sensors::CameraConfig DefaultFlightCamera();
  // Throws InputError naming the first invalid field.
  void Validate() const;
};

template <class Archive>
void FlightConfig::SerializeFlightSection(Archive* a) {
  if constexpr (Archive::kReading) {
    if (a->Has("profile")) {
      a->Visit("profile", &profile, FlightProfileNames());
      ApplyProfile(profile, this);
    }
    if (a->Has("retry")) ReadRetry(a->reader(), &retry);
  }
  SerializeFlightLoopKeys(a);
  SerializeFlightHabitKeys(a);
}

template <class Archive>
void FlightConfig::SerializeFlightLoopKeys(Archive* a) {
  a->Visit("replan_interval_s", &replan_interval_s, Positive());
  a->Visit("foresight_s", &foresight_s, NonNegative());
  a->Visit("camera_rate_hz", &camera_rate_hz, Positive());
  a->Visit("map_render", &map_render, MapRenderNames());
  a->Visit("control_rate_hz", &control_rate_hz, Positive());
  a->Visit("dynamics_step_s", &dynamics_step_s, Positive());
  a->Visit("timeout_s", &timeout_s, Positive());
  a->Visit("vehicle_radius_m", &vehicle_radius_m, NonNegative());
  a->Visit("goal_tolerance_m", &goal_tolerance_m, Positive());
  a->Visit("local_target_distance_m", &local_target.distance_m, Positive());
  a->Visit("local_target_clearance_m", &local_target.min_clearance_m);
  a->Visit("local_target_shift_step_m", &local_target.shift_step_m, Positive());
  a->Visit("local_target_max_shift_m", &local_target.max_shift_m, NonNegative());
  a->Visit("target_speed_fraction", &local_target.speed_fraction, NonNegative());
  a->Visit("piece_count", &piece_count);
  a->Visit("dimension", &dimension);
  a->Visit("latency_model", &latency_model, LatencyModelNames());
  a->Visit("latency_clock", &latency_clock, LatencyClockNames());
  a->Visit("latency_scale", &latency_scale, NonNegative());
  a->Visit("injected_delay_s", &injected_delay_s, NonNegative());
  a->Visit("fixed_latency_s", &fixed_latency_s, NonNegative());
  a->Visit("planner_failure_limit", &planner_failure_limit);
  a->Visit("accept_min_clearance_m", &accept_min_clearance_m);
  // Written only when set, so that configs (and run keys) from before the option are unchanged.
  if (Archive::kReading || accept_max_speed_ratio > 0) {
    a->Visit("accept_max_speed_ratio", &accept_max_speed_ratio, NonNegative());
  }
  a->Visit("init_budget_ms", &init_budget_ms, NonNegative());
  a->Visit("position_noise_stddev_m", &position_noise_stddev_m, NonNegative());
  a->Visit("velocity_noise_stddev_mps", &velocity_noise_stddev_mps, NonNegative());
  a->Visit("yaw_hold_speed_mps", &yaw_hold_speed_mps, NonNegative());
  a->Visit("sample_interval_s", &sample_interval_s, Positive());
  a->Visit("quality_safe_distance_m", &quality_safe_distance_m, NonNegative());
  a->Visit("quality_obstacle_weight", &quality_obstacle_weight, NonNegative());
  if constexpr (!Archive::kReading) a->Visit("retry", &retry);
}

template <class Archive>
void FlightConfig::SerializeFlightHabitKeys(Archive* a) {
  // The keys below: VisitUnlessDefault, always written under a profile. The profile itself was
  // read first, above.
  const bool all = profile != FlightProfile::kNone;
  if constexpr (!Archive::kReading) {
    VisitUnlessDefault(a, all, "profile", &profile, FlightProfile::kNone, FlightProfileNames());
  }
  VisitUnlessDefault(a, all, "estimate_model", &estimate_model, EstimateModel::kWhite,
                     EstimateModelNames());
  VisitUnlessDefault(a, all, "gm_position_sigma_m", &gm_position_sigma_m, 0.01, NonNegative());
  VisitUnlessDefault(a, all, "gm_velocity_sigma_mps", &gm_velocity_sigma_mps, 0.02,
                     NonNegative());
  VisitUnlessDefault(a, all, "gm_time_constant_s", &gm_time_constant_s, 1.0, Positive());
  VisitUnlessDefault(a, all, "estimate_rate_hz", &estimate_rate_hz, 30.0, Positive());
  VisitUnlessDefault(a, all, "estimate_delay_s", &estimate_delay_s, 0.0, NonNegative());
  VisitUnlessDefault(a, all, "reference_clock", &reference_clock, ReferenceClock::kSim,
                     ReferenceClockNames());
  VisitUnlessDefault(a, all, "tick_drift", &tick_drift, 0.0, NonNegative());
  VisitUnlessDefault(a, all, "setpoint_hold", &setpoint_hold, SetpointHold::kExtrapolate,
                     SetpointHoldNames());
  VisitUnlessDefault(a, all, "start_acceleration", &start_acceleration,
                     StartAcceleration::kReference, StartAccelerationNames());
  VisitUnlessDefault(a, all, "yaw_mode", &yaw_mode, YawMode::kVelocity, YawModeNames());
  VisitUnlessDefault(a, all, "tracking_metric", &tracking_metric, TrackingMetric::kTruth,
                     TrackingMetricNames());
}

// Reads `json` (an object of sections) on top of `base`; `source` names the file or flag and
// `path` the key path of `json` in it ("planners[1].overrides"; "" at its top level).
FlightConfig FlightConfigFromJson(const nlohmann::json& json, const std::string& source,
                                  const FlightConfig& base = {}, const std::string& path = "");
// The resolved configuration, every key present.
nlohmann::json ToJson(const FlightConfig& config);
// Applies "section.key=value" overrides in order; InputError naming a malformed or unknown key.
void ApplyOverrides(const std::vector<std::string>& overrides, FlightConfig* config);

}  // namespace warmstart::sim
