// warmstart.Observation (python/observation.h): numpy views of the observation's parts, made
// when asked for.
#include "python/observation.h"

#include <stdexcept>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/error.h"
#include "mapping/esdf.h"
#include "python/arrays.h"

namespace warmstart::python {

const Observation& ObservationHandle::get() const {
  if (observation_ == nullptr) {
    throw std::runtime_error(
        "this Observation belonged to an initializer call that has returned; copy what you "
        "need during the call");
  }
  return *observation_;
}

namespace {

py::dict StateToDict(const State& state) {
  py::dict out;
  out["position"] = Eigen::Vector3d(state.position);
  out["velocity"] = Eigen::Vector3d(state.velocity);
  out["acceleration"] = Eigen::Vector3d(state.acceleration);
  return out;
}

py::object DepthArray(const Observation& obs) {
  if (obs.depth == nullptr) return py::none();
  const DepthImage& depth = *obs.depth;
  py::array_t<float> image({depth.height(), depth.width()});
  std::copy(depth.depth_m.begin(), depth.depth_m.end(), image.mutable_data());
  return std::move(image);
}

// The ESDF at each row of `points` (N x 3, or N x 2 on the start altitude's plane), metres.
py::array_t<double> EsdfAt(const Observation& obs, const Eigen::MatrixXd& points) {
  if (obs.map == nullptr) throw InputError("esdf: this observation has no map");
  return MapDistances(*obs.map, points, obs.start.position.z(), "esdf");
}

// The map snapshot's ESDF grid (distances, origin_m, resolution_m; (ny, nx) or (nz, ny, nx)),
// or None for a map that is not a grid.
py::object EsdfGrid(const Observation& obs) {
  const auto* grid = dynamic_cast<const mapping::EsdfMap*>(obs.map);
  if (grid == nullptr) return py::none();
  py::dict out;
  out["distances"] = GridArray<float>(*grid, grid->distances_m());
  out["origin_m"] = Eigen::Vector3d(grid->geometry().origin_m);
  out["resolution_m"] = grid->resolution();
  return std::move(out);
}

// The previous trajectory: its piece durations, the positions where pieces join (3 x (M+1)) and
// the time on it that corresponds to the planning start; None when there is none.
py::object PreviousOf(const Observation& obs) {
  if (obs.previous == nullptr || obs.previous->empty()) return py::none();
  Eigen::VectorXd durations(obs.previous->piece_count());
  for (int i = 0; i < durations.size(); ++i) durations[i] = obs.previous->pieces()[i].duration_s;
  py::dict out;
  out["durations_s"] = durations;
  out["joints"] = Eigen::MatrixXd(obs.previous->JointPositions());
  out["time_at_start_s"] = obs.previous_time_at_start_s;
  out["duration_s"] = obs.previous->duration_s();
  return std::move(out);
}

}  // namespace

void BindObservation(py::module_& m) {
  py::class_<ObservationHandle, std::shared_ptr<ObservationHandle>>(
      m, "Observation", "What an initializer sees for one replanning problem (read-only).")
      .def_property_readonly(
          "depth", [](const ObservationHandle& h) { return DepthArray(h.get()); },
          "depth image, H x W float32 metres (+inf: no return); None without a camera")
      .def_property_readonly(
          "T_world_body",
          [](const ObservationHandle& h) { return Eigen::Matrix4d(h.get().T_world_body.matrix()); },
          "drone pose, 4 x 4")
      .def_property_readonly(
          "attitude",
          [](const ObservationHandle& h) { return Eigen::Matrix3d(h.get().T_world_body.linear()); },
          "drone attitude R_world_body, 3 x 3")
      .def_property_readonly(
          "body_velocity",
          [](const ObservationHandle& h) { return Eigen::Vector3d(h.get().body_velocity); },
          "m/s, body frame")
      .def_property_readonly(
          "start", [](const ObservationHandle& h) { return StateToDict(h.get().start); },
          "planning start: position, velocity, acceleration (world frame)")
      .def_property_readonly(
          "target", [](const ObservationHandle& h) { return StateToDict(h.get().target); },
          "local target: position, velocity, acceleration (world frame)")
      .def("esdf",
           [](const ObservationHandle& h, const Eigen::MatrixXd& points) {
             return EsdfAt(h.get(), points);
           },
           py::arg("points"),
           "distance to the nearest obstacle of the map snapshot at each row of points (N x 3, "
           "or N x 2 on the start's altitude), metres")
      .def_property_readonly(
          "esdf_grid", [](const ObservationHandle& h) { return EsdfGrid(h.get()); },
          "the map snapshot's ESDF as a grid: distances (metres, (ny, nx) or (nz, ny, nx)), "
          "origin_m (min corner of cell 0), resolution_m; None for a map that is not a grid")
      .def_property_readonly(
          "map_resolution_m",
          [](const ObservationHandle& h) {
            return h.get().map ? h.get().map->resolution() : 0.0;
          })
      .def_property_readonly(
          "previous", [](const ObservationHandle& h) { return PreviousOf(h.get()); },
          "the last accepted trajectory (durations_s, joints 3 x (M+1), time_at_start_s, "
          "duration_s), or None")
      .def_property_readonly("seed", [](const ObservationHandle& h) { return h.get().seed; })
      .def_property_readonly("M", [](const ObservationHandle& h) { return h.get().piece_count; },
                             "pieces")
      .def_property_readonly("D", [](const ObservationHandle& h) { return h.get().dimension; },
                             "dimension of the waypoints (2: the start altitude's plane)")
      .def_property_readonly(
          "max_speed_mps", [](const ObservationHandle& h) { return h.get().max_speed_mps; })
      .def_property_readonly(
          "min_piece_duration_s",
          [](const ObservationHandle& h) { return h.get().min_piece_duration_s; })
      .def_property_readonly(
          "max_piece_duration_s",
          [](const ObservationHandle& h) { return h.get().max_piece_duration_s; });
}

}  // namespace warmstart::python
