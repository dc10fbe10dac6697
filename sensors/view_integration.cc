#include "sensors/view_integration.h"

#include <chrono>
#include <cmath>
#include <string>

#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart::sensors {

Eigen::Isometry3d CameraPoseInWorld(const DepthCamera& camera,
                                    const Eigen::Isometry3d& T_world_body) {
  return T_world_body * camera.config().T_body_camera;
}

TraceRegion MapTraceRegion(const mapping::OccupancyMap& map) {
  TraceRegion region;
  region.box = map.RayBox();
  region.max_length_m = map.config().max_range_m;
  region.min_length_m = map.config().min_range_m;
  return region;
}

IntegratedView RenderAndIntegrate(const DepthCamera& camera, const Eigen::Isometry3d& T_world_body,
                                  double stamp_s, mapping::OccupancyMap* map) {
  using Clock = std::chrono::steady_clock;
  IntegratedView view;
  const auto t0 = Clock::now();
  view.depth = camera.Render(T_world_body, stamp_s);
  const auto t1 = Clock::now();
  view.stats = map->Integrate(view.depth, CameraPoseInWorld(camera, T_world_body));
  const auto t2 = Clock::now();
  view.render_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  view.integrate_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return view;
}

mapping::MappingConfig MappingConfigForWorld(const worlds::World& world, int dimension,
                                             double altitude_m, mapping::MappingConfig base) {
  if (dimension != 2 && dimension != 3) {
    throw InputError("dimension: expected 2 or 3, got " + std::to_string(dimension));
  }
  base.bounds_min_m = world.bounds.min;
  base.bounds_max_m = world.bounds.max;
  if (dimension == 2) {
    base.layout = mapping::MapLayout::k2d;
    const double half_band_m = 0.5 * (base.band_max_z_m - base.band_min_z_m);
    base.band_min_z_m = altitude_m - half_band_m;
    base.band_max_z_m = altitude_m + half_band_m;
  } else {
    base.layout = mapping::MapLayout::k3d;
  }
  return base;
}

std::vector<Eigen::Isometry3d> PosesFromJson(const nlohmann::json& json,
                                             const std::string& source) {
  if (!json.is_array()) {
    std::string got = json.dump();
    if (got.size() > 60) got = got.substr(0, 57) + "...";
    throw InputError(source + ": top level: expected an array of poses, got " + got);
  }
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    const nlohmann::json& entry = json[i];
    const std::string path = "[" + std::to_string(i) + "]";
    Eigen::Vector3d position;
    double yaw_rad = 0;
    if (entry.is_array()) {
      bool ok = entry.size() == 4;
      for (size_t a = 0; ok && a < 4; ++a) {
        ok = entry[a].is_number() && std::isfinite(entry[a].get<double>());
      }
      if (!ok) {
        std::string got = entry.dump();
        if (got.size() > 60) got = got.substr(0, 57) + "...";
        throw InputError(source + ": " + path +
                         ": expected [x, y, z, yaw_rad] (4 finite numbers), got " + got);
      }
      position =
          Eigen::Vector3d(entry[0].get<double>(), entry[1].get<double>(), entry[2].get<double>());
      yaw_rad = entry[3].get<double>();
    } else if (entry.is_object()) {
      JsonObjectReader reader(entry, source, path);
      position = reader.Vector3("position");
      yaw_rad = reader.Number("yaw_rad");
      reader.ExpectNoUnknownKeys();
    } else {
      std::string got = entry.dump();
      if (got.size() > 60) got = got.substr(0, 57) + "...";
      throw InputError(
          source + ": " + path +
          ": expected {\"position\": [x, y, z], \"yaw_rad\": r} or [x, y, z, yaw_rad], "
          "got " +
          got);
    }
    poses.push_back(PoseFromYaw(position, yaw_rad));
  }
  return poses;
}

std::vector<Eigen::Isometry3d> LoadPoses(const std::string& path) {
  return PosesFromJson(ReadJsonFile(path), path);
}

}  // namespace warmstart::sensors
