// Worlds (warmstart.World), depth images (render_depth) and maps (warmstart.Map).
#include <memory>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "apps/world_source.h"
#include "common/config_archive.h"
#include "common/error.h"
#include "mapping/map_io.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "sensors/depth_camera.h"
#include "sensors/view_integration.h"
#include "worlds/known_map.h"
#include "worlds/scene_generator.h"
#include "worlds/sdf_import.h"
#include "worlds/world_file.h"
#include "worlds/world_json.h"
#include "worlds/world_stats.h"

namespace warmstart::python {
namespace {

PyWorld Generate(const std::string& scene, uint64_t seed) {
  py::gil_scoped_release release;
  return {worlds::GenerateScene(scene, seed), scene + " seed " + std::to_string(seed), {}};
}

PyWorld Load(const std::string& path, const std::vector<std::string>& model_path) {
  py::gil_scoped_release release;
  PyWorld out;
  out.source = path;
  worlds::SdfImportOptions options;
  options.model_paths = model_path;
  out.world = worlds::LoadWorldFile(path, options, &out.warnings);
  return out;
}

// A camera config: the defaults, then `camera` (a dict of the flight config's camera keys).
sensors::CameraConfig CameraOf(const py::object& camera) {
  sensors::CameraConfig config;
  if (!camera.is_none()) ApplyJson(PythonToJson(camera, "camera"), "camera", &config);
  config.Validate();
  return config;
}

py::array_t<float> ImageArray(const DepthImage& image) {
  py::array_t<float> out({image.height(), image.width()});
  std::copy(image.depth_m.begin(), image.depth_m.end(), out.mutable_data());
  return out;
}

py::array_t<float> RenderDepth(const PyWorld& world, const Eigen::Vector3d& position_m,
                               double yaw_rad, const py::object& camera) {
  const sensors::CameraConfig config = CameraOf(camera);
  DepthImage image;
  {
    py::gil_scoped_release release;
    const sensors::DepthCamera depth_camera(world.world, config);
    image = depth_camera.Render(sensors::PoseFromYaw(position_m, yaw_rad), 0.0);
  }
  return ImageArray(image);
}

Eigen::Isometry3d PoseOf(const py::handle& pose, int index) {
  const std::string where = "poses[" + std::to_string(index) + "]";
  const py::dict entry = py::cast<py::dict>(pose);
  if (!entry.contains("position")) throw InputError(where + ": expected a \"position\" key");
  const auto position = entry["position"].cast<Eigen::Vector3d>();
  const double yaw = entry.contains("yaw_rad") ? entry["yaw_rad"].cast<double>() : 0.0;
  return sensors::PoseFromYaw(position, yaw);
}

// As `warmstart map`: depth images rendered at each pose, integrated into one map.
PyMap MapFromDepth(const PyWorld& world, const py::list& poses, const py::object& mapping_patch,
                   const py::object& camera) {
  mapping::MappingConfig config;
  if (!mapping_patch.is_none()) {
    ApplyJsonAndValidate(PythonToJson(mapping_patch, "mapping"), "mapping", &config);
  }
  std::vector<Eigen::Isometry3d> body_poses;
  for (size_t i = 0; i < poses.size(); ++i) body_poses.push_back(PoseOf(poses[i], int(i)));
  if (body_poses.empty()) throw InputError("poses: expected at least one pose, got []");
  const sensors::CameraConfig camera_config = CameraOf(camera);
  py::gil_scoped_release release;
  const sensors::DepthCamera depth_camera(world.world, camera_config);
  mapping::OccupancyMap occupancy(config);
  for (size_t i = 0; i < body_poses.size(); ++i) {
    sensors::RenderAndIntegrate(depth_camera, body_poses[i], static_cast<double>(i), &occupancy);
  }
  auto snapshot = occupancy.Snapshot();
  return {snapshot, std::string(snapshot->unknown_policy_name())};
}

// As `solve`'s known maps: the true world rasterised.
PyMap MapFromWorld(const PyWorld& world, double resolution_m, py::object altitude_m,
                   int dimension) {
  worlds::KnownMapConfig config;
  config.resolution_m = resolution_m;
  config.altitude_m = altitude_m.is_none() ? world.world.start.z() : altitude_m.cast<double>();
  config.dimension = dimension;
  if (!(resolution_m > 0)) throw InputError("resolution_m: expected a number > 0");
  if (dimension != 2 && dimension != 3) throw InputError("dimension: expected 2 or 3");
  py::gil_scoped_release release;
  return {std::shared_ptr<const mapping::EsdfMap>(worlds::MakeKnownMap(world.world, config)),
          "occupied"};
}

py::array_t<double> Distances(const PyMap& map, const Eigen::MatrixXd& points) {
  return MapDistances(*map.map, points, std::nullopt, "distance");
}

void BindWorld(py::module_& m) {
  py::class_<PyWorld>(m, "World", "A world: bounds, start, goal and obstacles.")
      .def_static("generate", &Generate, py::arg("scene"), py::arg("seed") = 0,
                  "a built-in scene (see `warmstart world list`) made with this seed")
      .def_static("load", &Load, py::arg("path"), py::arg("model_path") = std::vector<std::string>{},
                  "a warmstart.world/1 file, or a Gazebo .world/.sdf file (imported)")
      .def_static("import_sdf", &Load, py::arg("path"),
                  py::arg("model_path") = std::vector<std::string>{},
                  "a Gazebo .world/.sdf file; model_path: directories for model:// includes")
      .def("save", [](const PyWorld& w, const std::string& path) { worlds::SaveWorld(w.world, path); },
           py::arg("path"), py::call_guard<py::gil_scoped_release>(), "writes it as warmstart.world/1 JSON")
      .def("stats",
           [](const PyWorld& w, double grid_step_m) {
             worlds::WorldStats stats;
             {
               py::gil_scoped_release release;
               stats = worlds::ComputeWorldStats(w.world, grid_step_m);
             }
             return JsonToPython(apps::StatsJson(w.source, w.world, stats, w.warnings));
           },
           py::arg("grid_step_m") = 0.1, "the warmstart.world-stats/1 object of `world stats --json`")
      .def_property_readonly("obstacles",
                             [](const PyWorld& w) {
                               py::list out;
                               for (const auto& o : w.world.obstacles) {
                                 out.append(JsonToPython(worlds::ObstacleToJson(o)));
                               }
                               return out;
                             },
                             "each obstacle as in warmstart.world/1")
      .def_property_readonly("name", [](const PyWorld& w) { return w.world.name; })
      .def_property_readonly("start", [](const PyWorld& w) { return Eigen::Vector3d(w.world.start); })
      .def_property_readonly("goal", [](const PyWorld& w) { return Eigen::Vector3d(w.world.goal); })
      .def_property_readonly("bounds",
                             [](const PyWorld& w) { return JsonToPython(apps::BoxJson(w.world.bounds)); })
      .def_readonly("warnings", &PyWorld::warnings, "what the import could not convert exactly")
      .def_readonly("source", &PyWorld::source)
      .def("to_json", [](const PyWorld& w) { return JsonToPython(worlds::WorldToJson(w.world)); })
      .def("__repr__", [](const PyWorld& w) {
        return "<warmstart.World " + w.source + ": " + std::to_string(w.world.obstacles.size()) +
               " obstacles>";
      });
}

void BindMap(py::module_& m) {
  py::class_<PyMap>(m, "Map", "An occupancy grid and its ESDF.")
      .def_static("from_depth", &MapFromDepth, py::arg("world"), py::arg("poses"),
                  py::arg("mapping") = py::none(), py::arg("camera") = py::none(),
                  "as `warmstart map`: depth images rendered at each pose ({\"position\": [x, y, "
                  "z], \"yaw_rad\": r}) integrated into one map (mapping: the map config's keys)")
      .def_static("from_world", &MapFromWorld, py::arg("world"), py::arg("resolution_m") = 0.1,
                  py::arg("altitude_m") = py::none(), py::arg("dimension") = 2,
                  "as `solve`'s known maps: the true world rasterised")
      .def_property_readonly("occupancy",
                             [](const PyMap& p) { return GridArray<uint8_t>(*p.map, p.map->states()); },
                             "cell states: 0 free, 1 occupied, 2 unknown; (ny, nx) or (nz, ny, nx)")
      .def_property_readonly("esdf",
                             [](const PyMap& p) {
                               return GridArray<float>(*p.map, p.map->distances_m());
                             },
                             "distance to the nearest obstacle at each cell centre, metres")
      .def_property_readonly("origin_m",
                             [](const PyMap& p) { return Eigen::Vector3d(p.map->geometry().origin_m); },
                             "min corner of cell (0, 0, 0)")
      .def_property_readonly("resolution_m", [](const PyMap& p) { return p.map->resolution(); })
      .def_readonly("unknown_policy", &PyMap::unknown_policy)
      .def("distance", &Distances, py::arg("points"),
           "interpolated ESDF at each row of points (N x 3), metres")
      .def("save", [](const PyMap& p, const std::string& path) {
             mapping::WriteJson(*p.map, p.unknown_policy, path);
           }, py::arg("path"), py::call_guard<py::gil_scoped_release>(),
           "writes it as `warmstart map -o FILE.json` does");
}

}  // namespace

void BindWorlds(py::module_& m) {
  BindWorld(m);
  BindMap(m);
  m.def("render_depth", &RenderDepth, py::arg("world"), py::arg("position"), py::arg("yaw") = 0.0,
        py::arg("camera") = py::none(),
        "the depth image (H x W float32 metres, +inf: no return) from a body pose; camera: the "
        "flight config's camera keys (width_px, height_px, ...)");
}

}  // namespace warmstart::python
