#include "sim/flight_config.h"

#include "common/error.h"
#include "common/json_reader.h"
#include "optimizer/config_json.h"

namespace warmstart::sim {
namespace {

void ReadRetry(JsonObjectReader* flight, RetryPolicy* retry) {
  const nlohmann::json& value = flight->Raw("retry");
  if (value.is_string()) {
    const std::string mode = value.get<std::string>();
    if (mode == "paper") {
      *retry = RetryPolicy{};
      retry->enabled = true;
    } else if (mode == "off") {
      retry->enabled = false;
    } else {
      flight->Fail("retry", "\"paper\", \"off\" or an object", value);
    }
    return;
  }
  if (!value.is_object()) flight->Fail("retry", "\"paper\", \"off\" or an object", value);
  JsonObjectReader r = flight->Object("retry");
  retry->enabled = r.Bool("enabled", true);
  retry->attempts = r.Integer("attempts", retry->attempts);
  if (retry->attempts < 1) r.Fail("attempts", "an integer >= 1", retry->attempts);
  retry->sigma_m = r.NonNegativeNumber("sigma_m", retry->sigma_m);
  retry->collision_cost_tol = r.NonNegativeNumber("collision_cost_tol", retry->collision_cost_tol);
  r.ExpectNoUnknownKeys();
}

void ReadFlight(JsonObjectReader r, FlightConfig* c) {
  if (r.Has("retry")) ReadRetry(&r, &c->retry);
  c->replan_interval_s = r.PositiveNumber("replan_interval_s", c->replan_interval_s);
  c->foresight_s = r.NonNegativeNumber("foresight_s", c->foresight_s);
  c->camera_rate_hz = r.PositiveNumber("camera_rate_hz", c->camera_rate_hz);
  c->map_render = r.Choice("map_render", {"full", "strided"}, ToString(c->map_render)) == "full"
                      ? MapRender::kFull
                      : MapRender::kStrided;
  c->control_rate_hz = r.PositiveNumber("control_rate_hz", c->control_rate_hz);
  c->dynamics_step_s = r.PositiveNumber("dynamics_step_s", c->dynamics_step_s);
  c->timeout_s = r.PositiveNumber("timeout_s", c->timeout_s);
  c->vehicle_radius_m = r.NonNegativeNumber("vehicle_radius_m", c->vehicle_radius_m);
  c->goal_tolerance_m = r.PositiveNumber("goal_tolerance_m", c->goal_tolerance_m);
  LocalTargetConfig& t = c->local_target;
  t.distance_m = r.PositiveNumber("local_target_distance_m", t.distance_m);
  t.min_clearance_m = r.Number("local_target_clearance_m", t.min_clearance_m);
  t.shift_step_m = r.PositiveNumber("local_target_shift_step_m", t.shift_step_m);
  t.max_shift_m = r.NonNegativeNumber("local_target_max_shift_m", t.max_shift_m);
  t.speed_fraction = r.NonNegativeNumber("target_speed_fraction", t.speed_fraction);
  c->piece_count = r.Integer("piece_count", c->piece_count);
  c->dimension = r.Integer("dimension", c->dimension);
  c->latency_model =
      r.Choice("latency_model", {"measured", "fixed"}, ToString(c->latency_model)) == "fixed"
          ? LatencyModel::kFixed
          : LatencyModel::kMeasured;
  c->latency_clock = r.Choice("latency_clock", {"wall", "cpu"}, ToString(c->latency_clock)) == "cpu"
                         ? LatencyClock::kCpu
                         : LatencyClock::kWall;
  c->latency_scale = r.NonNegativeNumber("latency_scale", c->latency_scale);
  c->injected_delay_s = r.NonNegativeNumber("injected_delay_s", c->injected_delay_s);
  c->fixed_latency_s = r.NonNegativeNumber("fixed_latency_s", c->fixed_latency_s);
  c->planner_failure_limit = r.Integer("planner_failure_limit", c->planner_failure_limit);
  c->accept_min_clearance_m = r.Number("accept_min_clearance_m", c->accept_min_clearance_m);
  c->accept_max_speed_ratio =
      r.NonNegativeNumber("accept_max_speed_ratio", c->accept_max_speed_ratio);
  c->init_budget_ms = r.NonNegativeNumber("init_budget_ms", c->init_budget_ms);
  c->position_noise_stddev_m =
      r.NonNegativeNumber("position_noise_stddev_m", c->position_noise_stddev_m);
  c->velocity_noise_stddev_mps =
      r.NonNegativeNumber("velocity_noise_stddev_mps", c->velocity_noise_stddev_mps);
  c->yaw_hold_speed_mps = r.NonNegativeNumber("yaw_hold_speed_mps", c->yaw_hold_speed_mps);
  c->sample_interval_s = r.PositiveNumber("sample_interval_s", c->sample_interval_s);
  c->quality_safe_distance_m =
      r.NonNegativeNumber("quality_safe_distance_m", c->quality_safe_distance_m);
  c->quality_obstacle_weight =
      r.NonNegativeNumber("quality_obstacle_weight", c->quality_obstacle_weight);
  r.ExpectNoUnknownKeys();
}

void ReadVehicle(JsonObjectReader r, VehicleParams* v) {
  v->mass_kg = r.PositiveNumber("mass_kg", v->mass_kg);
  v->inertia_kgm2 = r.Vector3("inertia_kgm2", v->inertia_kgm2);
  if ((v->inertia_kgm2.array() <= 0).any()) {
    r.Fail("inertia_kgm2", "three numbers > 0", r.json().at("inertia_kgm2"));
  }
  v->arm_length_m = r.PositiveNumber("arm_length_m", v->arm_length_m);
  v->max_rotor_thrust_n = r.PositiveNumber("max_rotor_thrust_n", v->max_rotor_thrust_n);
  v->min_rotor_thrust_n = r.NonNegativeNumber("min_rotor_thrust_n", v->min_rotor_thrust_n);
  v->yaw_torque_per_thrust_m =
      r.PositiveNumber("yaw_torque_per_thrust_m", v->yaw_torque_per_thrust_m);
  v->motor_time_constant_s = r.PositiveNumber("motor_time_constant_s", v->motor_time_constant_s);
  v->drag_coefficients_nspm = r.Vector3("drag_coefficients_nspm", v->drag_coefficients_nspm);
  if ((v->drag_coefficients_nspm.array() < 0).any()) {
    r.Fail("drag_coefficients_nspm", "three numbers >= 0", r.json().at("drag_coefficients_nspm"));
  }
  v->gravity_mps2 = r.PositiveNumber("gravity_mps2", v->gravity_mps2);
  r.ExpectNoUnknownKeys();
}

void ReadController(JsonObjectReader r, ControllerGains* g) {
  g->position_gain = r.Vector3("position_gain", g->position_gain);
  g->velocity_gain = r.Vector3("velocity_gain", g->velocity_gain);
  g->attitude_frequency_radps =
      r.PositiveNumber("attitude_frequency_radps", g->attitude_frequency_radps);
  g->yaw_frequency_radps = r.PositiveNumber("yaw_frequency_radps", g->yaw_frequency_radps);
  g->attitude_damping = r.PositiveNumber("attitude_damping", g->attitude_damping);
  g->max_tilt_deg = r.PositiveNumber("max_tilt_deg", g->max_tilt_deg);
  g->drag_feedforward = r.Bool("drag_feedforward", g->drag_feedforward);
  r.ExpectNoUnknownKeys();
}

void ReadCamera(JsonObjectReader r, sensors::CameraConfig* c) {
  c->width_px = r.Integer("width_px", c->width_px);
  c->height_px = r.Integer("height_px", c->height_px);
  c->horizontal_fov_deg = r.PositiveNumber("horizontal_fov_deg", c->horizontal_fov_deg);
  c->vertical_fov_deg = r.PositiveNumber("vertical_fov_deg", c->vertical_fov_deg);
  c->min_range_m = r.NonNegativeNumber("min_range_m", c->min_range_m);
  c->max_range_m = r.PositiveNumber("max_range_m", c->max_range_m);
  c->noise_stddev_per_m2 = r.NonNegativeNumber("noise_stddev_per_m2", c->noise_stddev_per_m2);
  c->num_threads = r.Integer("num_threads", c->num_threads);
  r.ExpectNoUnknownKeys();
}

nlohmann::json ToJson3(const Eigen::Vector3d& v) { return warmstart::ToJson(v); }

}  // namespace

const char* ToString(LatencyModel model) {
  return model == LatencyModel::kFixed ? "fixed" : "measured";
}
const char* ToString(MapRender mode) { return mode == MapRender::kFull ? "full" : "strided"; }
const char* ToString(LatencyClock clock) { return clock == LatencyClock::kCpu ? "cpu" : "wall"; }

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
  if (camera.width_px < 1) fail("camera.width_px", "an integer >= 1", camera.width_px);
  if (camera.height_px < 1) fail("camera.height_px", "an integer >= 1", camera.height_px);
  if (camera.num_threads < 1) fail("camera.num_threads", "an integer >= 1", camera.num_threads);
  map.Validate();
}

FlightConfig FlightConfigFromJson(const nlohmann::json& json, const std::string& source,
                                  const FlightConfig& base) {
  FlightConfig c = base;
  JsonObjectReader r(json, source);
  if (r.Has("flight")) ReadFlight(r.Object("flight"), &c);
  if (r.Has("vehicle")) ReadVehicle(r.Object("vehicle"), &c.vehicle);
  if (r.Has("controller")) ReadController(r.Object("controller"), &c.controller);
  if (r.Has("camera")) ReadCamera(r.Object("camera"), &c.camera);
  if (r.Has("map")) {
    const nlohmann::json& patch = r.Raw("map");
    if (!patch.is_object()) r.Fail("map", "an object", patch);
    nlohmann::json merged = mapping::ToJson(c.map);
    for (auto it = patch.begin(); it != patch.end(); ++it) merged[it.key()] = it.value();
    // Unknown keys are reported by the mapping reader against the patch's own keys.
    c.map = mapping::MappingConfigFromJson(merged, source + ": map");
  }
  if (r.Has("optimizer")) {
    c.optimizer = optimizer::OptimizerConfigFromJson(r.Object("optimizer"), c.optimizer);
  }
  r.ExpectNoUnknownKeys();
  try {
    c.Validate();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return c;
}

nlohmann::json ToJson(const FlightConfig& c) {
  nlohmann::json flight = {
      {"replan_interval_s", c.replan_interval_s},
      {"foresight_s", c.foresight_s},
      {"camera_rate_hz", c.camera_rate_hz},
      {"map_render", ToString(c.map_render)},
      {"control_rate_hz", c.control_rate_hz},
      {"dynamics_step_s", c.dynamics_step_s},
      {"timeout_s", c.timeout_s},
      {"vehicle_radius_m", c.vehicle_radius_m},
      {"goal_tolerance_m", c.goal_tolerance_m},
      {"local_target_distance_m", c.local_target.distance_m},
      {"local_target_clearance_m", c.local_target.min_clearance_m},
      {"local_target_shift_step_m", c.local_target.shift_step_m},
      {"local_target_max_shift_m", c.local_target.max_shift_m},
      {"target_speed_fraction", c.local_target.speed_fraction},
      {"piece_count", c.piece_count},
      {"dimension", c.dimension},
      {"latency_model", ToString(c.latency_model)},
      {"latency_clock", ToString(c.latency_clock)},
      {"latency_scale", c.latency_scale},
      {"injected_delay_s", c.injected_delay_s},
      {"fixed_latency_s", c.fixed_latency_s},
      {"planner_failure_limit", c.planner_failure_limit},
      {"accept_min_clearance_m", c.accept_min_clearance_m},
      {"init_budget_ms", c.init_budget_ms},
      {"position_noise_stddev_m", c.position_noise_stddev_m},
      {"velocity_noise_stddev_mps", c.velocity_noise_stddev_mps},
      {"yaw_hold_speed_mps", c.yaw_hold_speed_mps},
      {"sample_interval_s", c.sample_interval_s},
      {"quality_safe_distance_m", c.quality_safe_distance_m},
      {"quality_obstacle_weight", c.quality_obstacle_weight},
      {"retry",
       {{"enabled", c.retry.enabled},
        {"attempts", c.retry.attempts},
        {"sigma_m", c.retry.sigma_m},
        {"collision_cost_tol", c.retry.collision_cost_tol}}},
  };
  // Written only when set, so that configs (and run keys) from before the option are unchanged.
  if (c.accept_max_speed_ratio > 0) flight["accept_max_speed_ratio"] = c.accept_max_speed_ratio;
  const VehicleParams& v = c.vehicle;
  nlohmann::json vehicle = {
      {"mass_kg", v.mass_kg},
      {"inertia_kgm2", ToJson3(v.inertia_kgm2)},
      {"arm_length_m", v.arm_length_m},
      {"max_rotor_thrust_n", v.max_rotor_thrust_n},
      {"min_rotor_thrust_n", v.min_rotor_thrust_n},
      {"yaw_torque_per_thrust_m", v.yaw_torque_per_thrust_m},
      {"motor_time_constant_s", v.motor_time_constant_s},
      {"drag_coefficients_nspm", ToJson3(v.drag_coefficients_nspm)},
      {"gravity_mps2", v.gravity_mps2},
  };
  const ControllerGains& g = c.controller;
  nlohmann::json controller = {
      {"position_gain", ToJson3(g.position_gain)},
      {"velocity_gain", ToJson3(g.velocity_gain)},
      {"attitude_frequency_radps", g.attitude_frequency_radps},
      {"yaw_frequency_radps", g.yaw_frequency_radps},
      {"attitude_damping", g.attitude_damping},
      {"max_tilt_deg", g.max_tilt_deg},
      {"drag_feedforward", g.drag_feedforward},
  };
  const sensors::CameraConfig& cam = c.camera;
  nlohmann::json camera = {
      {"width_px", cam.width_px},
      {"height_px", cam.height_px},
      {"horizontal_fov_deg", cam.horizontal_fov_deg},
      {"vertical_fov_deg", cam.vertical_fov_deg},
      {"min_range_m", cam.min_range_m},
      {"max_range_m", cam.max_range_m},
      {"noise_stddev_per_m2", cam.noise_stddev_per_m2},
      {"num_threads", cam.num_threads},
  };
  return {{"flight", flight},
          {"vehicle", vehicle},
          {"controller", controller},
          {"camera", camera},
          {"map", mapping::ToJson(c.map)},
          {"optimizer", optimizer::ToJson(c.optimizer)}};
}

void ApplyOverrides(const std::vector<std::string>& overrides, FlightConfig* config) {
  for (const std::string& item : overrides) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set: expected section.key=value, got \"" + item + "\"");
    }
    const std::string key = item.substr(0, eq);
    const std::string text = item.substr(eq + 1);
    const size_t dot = key.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == key.size() ||
        key.find('.', dot + 1) != std::string::npos) {
      throw InputError("--set: " + key +
                       ": expected a key of the form section.key (sections: "
                       "flight, vehicle, controller, camera, map, optimizer)");
    }
    nlohmann::json value;
    try {
      value = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      value = text;
    }
    nlohmann::json patch;
    patch[key.substr(0, dot)][key.substr(dot + 1)] = value;
    *config = FlightConfigFromJson(patch, "--set " + key, *config);
  }
}

}  // namespace warmstart::sim
