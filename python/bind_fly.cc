// Flights (fly): `warmstart fly`'s library calls, returning the warmstart.flight/1 record and the
// flown and desired trajectories as arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common/error.h"
#include "python/bindings.h"
#include "sim/flight.h"
#include "sim/flight_config.h"
#include "sim/flight_record.h"
#include "worlds/scene_generator.h"

namespace warmstart::python {
namespace {

// As `fly --profile P --config FILE`: the profile, then the config sections given.
sim::FlightConfig FlightConfigOf(const py::object& config, const py::object& profile) {
  sim::FlightConfig out;
  if (!profile.is_none()) {
    out = sim::FlightConfigFromJson({{"flight", {{"profile", py::str(profile)}}}}, "profile");
  }
  if (!config.is_none()) out = sim::FlightConfigFromJson(PythonToJson(config, "config"), "config", out);
  return out;
}

// The trace's samples: t_s (N), flown and desired position and velocity (N x 3), yaw (N).
py::dict TrajectoriesOf(const sim::FlightTrace& trace) {
  const Eigen::Index n = static_cast<Eigen::Index>(trace.samples.size());
  Eigen::VectorXd t(n), yaw(n);
  Eigen::MatrixXd position(n, 3), velocity(n, 3), desired_position(n, 3), desired_velocity(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& s = trace.samples[k];
    t[k] = s.t_s;
    yaw[k] = s.yaw_rad;
    position.row(k) = s.position_m.transpose();
    velocity.row(k) = s.velocity_mps.transpose();
    desired_position.row(k) = s.desired_position_m.transpose();
    desired_velocity.row(k) = s.desired_velocity_mps.transpose();
  }
  py::dict flown, desired;
  flown["t_s"] = t;
  flown["position"] = position;
  flown["velocity"] = velocity;
  flown["yaw_rad"] = yaw;
  desired["t_s"] = t;
  desired["position"] = desired_position;
  desired["velocity"] = desired_velocity;
  py::dict out;
  out["flown"] = flown;
  out["desired"] = desired;
  return out;
}

py::dict Fly(const py::object& scene, const py::object& world, uint64_t seed,
             const std::string& initializer, const py::object& params, const py::object& config,
             uint64_t run_seed, const py::object& profile) {
  if (scene.is_none() == world.is_none()) {
    throw InputError("fly: give scene=NAME (with seed) or world=World, not both or neither");
  }
  sim::FlightInfo info;
  info.planner = initializer;
  info.run_seed = run_seed;
  info.planner_params = params.is_none() ? nlohmann::json::object() : PythonToJson(params, "params");
  const sim::FlightConfig flight_config = FlightConfigOf(config, profile);
  worlds::World flight_world;
  if (!scene.is_none()) {
    info.scene = py::str(scene);
    info.world_seed = seed;
  } else {
    const PyWorld& given = world.cast<const PyWorld&>();
    info.scene = given.source;
    flight_world = given.world;
  }
  const InitializerRegistry registry = PackageRegistry();  // copied with the GIL held
  nlohmann::json record;
  sim::FlightTrace trace;
  {
    py::gil_scoped_release release;
    if (!scene.is_none()) flight_world = worlds::GenerateScene(info.scene, seed);
    const sim::FlightResult result =
        sim::Fly(flight_world, registry, info, flight_config, &trace);
    record = sim::FlightRecordToJson(result, info, flight_config);
  }
  py::dict out = TrajectoriesOf(trace);
  out["record"] = JsonToPython(record);
  return out;
}

}  // namespace

void BindFly(py::module_& m) {
  m.def("fly", &Fly, py::kw_only(), py::arg("scene") = py::none(), py::arg("world") = py::none(),
        py::arg("seed") = 0, py::arg("initializer") = "uniform", py::arg("params") = py::none(),
        py::arg("config") = py::none(), py::arg("run_seed") = 0, py::arg("profile") = py::none(),
        "as `warmstart fly`: one flight with online replanning through scene (with seed) or "
        "world; config: the flight config's sections (flight, vehicle, camera, map, optimizer, "
        "...). Returns the warmstart.flight/1 record (\"record\") and the flown and desired "
        "trajectories (\"flown\", \"desired\": t_s, position, velocity as arrays)");
  m.def(
      "without_wall_clock_fields",
      [](const py::dict& record) {
        return JsonToPython(sim::WithoutWallClockFields(PythonToJson(record, "record")));
      },
      py::arg("record"),
      "a warmstart.flight/1 record without the fields that measure wall time (what two runs "
      "of the same flight may differ in)");
}

}  // namespace warmstart::python
