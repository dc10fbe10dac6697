#pragma once

// Glue between the depth camera and the online map: render a view of the true world from a body
// pose and integrate it into an OccupancyMap at the camera's world pose. Used by `warmstart map`,
// by `warmstart solve` (map_source "depth") and by the mapping tests; the map itself never sees
// the world, only the depth image and the camera pose.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/depth_image.h"
#include "mapping/mapping_config.h"
#include "mapping/occupancy_map.h"
#include "sensors/depth_camera.h"
#include "worlds/world.h"

namespace warmstart::sensors {

struct IntegratedView {
  DepthImage depth;                 // the rendered image
  mapping::IntegrationStats stats;  // what integrating it did to the map
  double render_ms = 0;             // wall time of the render
  double integrate_ms = 0;          // wall time of OccupancyMap::Integrate
};

// The camera's world pose for a body pose: T_world_body * camera.config().T_body_camera.
Eigen::Isometry3d CameraPoseInWorld(const DepthCamera& camera,
                                    const Eigen::Isometry3d& T_world_body);

// What `map` reads of an image (its ray box, min and max range), for a camera whose images feed
// only that map: see DepthCamera::Render.
TraceRegion MapTraceRegion(const mapping::OccupancyMap& map);

// Renders the view from T_world_body (stamped stamp_s) and integrates it into `map`.
IntegratedView RenderAndIntegrate(const DepthCamera& camera, const Eigen::Isometry3d& T_world_body,
                                  double stamp_s, mapping::OccupancyMap* map);

// A mapping config that covers `world`: `base` with the world's bounds; for dimension 2 the 2d
// layout with base's band width centred on altitude_m, for dimension 3 the 3d layout. InputError
// for any other dimension.
mapping::MappingConfig MappingConfigForWorld(const worlds::World& world, int dimension,
                                             double altitude_m, mapping::MappingConfig base = {});

// A list of body poses (no roll or pitch), e.g. the views `warmstart map` integrates: a JSON
// array whose entries are each {"position": [x, y, z], "yaw_rad": r} (both required, no other
// keys) or [x, y, z, yaw_rad]. Strict: anything else is an InputError naming `source` and the
// entry, e.g. "poses.json: [2].yaw_rad: expected a finite number, got ...".
std::vector<Eigen::Isometry3d> PosesFromJson(const nlohmann::json& json, const std::string& source);
// Reads the file and parses it as above.
std::vector<Eigen::Isometry3d> LoadPoses(const std::string& path);

}  // namespace warmstart::sensors
