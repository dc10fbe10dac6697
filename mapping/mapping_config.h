#pragma once

// MappingConfig, the online map's parameters (grid, ray casting, log-odds, unknown-space
// policy, ESDF), read and written through common/config_archive.h.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "common/config_archive.h"
#include "mapping/esdf.h"

namespace warmstart::mapping {

// How the distance transform treats cells that were never observed (or whose evidence is
// undecided, i.e. log-odds between the free and occupied thresholds). At() always reports
// such cells as kUnknown; only Distance() differs:
//   kFree ("free", the reference code's choice): unknown cells are not obstacles, so
//     Distance() at an unknown cell is the distance to the nearest occupied cell (positive).
//   kOccupied ("occupied"): unknown cells are obstacles in the EDT, so Distance() at an unknown
//     cell is minus the distance to the nearest free cell (negative; the cap
//     -esdf_max_distance_m deep inside unknown space, e.g. before the first frame).
//   kOptimisticWithinView ("optimistic-within-view"): unknown cells whose centre lies inside
//     the frustum of the most recently integrated frame (in front of the camera, projecting
//     into the image, within max_range_m) count as free, all other unknown cells as obstacles.
//     The 2D layout tests the frustum at the cell centre raised to the camera height clamped to
//     the band. The in-view set moves with each frame.
enum class UnknownPolicy { kFree, kOccupied, kOptimisticWithinView };

// "free", "occupied", "optimistic-within-view".
std::string_view UnknownPolicyName(UnknownPolicy policy);
// The inverse of UnknownPolicyName; throws InputError listing the valid names.
UnknownPolicy ParseUnknownPolicy(const std::string& name);

enum class MapLayout {
  k2d,  // one layer of cells over the flight-altitude band; rays in horizontal projection
  k3d,  // voxels
};
std::string_view MapLayoutName(MapLayout layout);  // "2d", "3d"
const EnumNames<UnknownPolicy>& UnknownPolicyNames();
const EnumNames<MapLayout>& MapLayoutNames();

// Online mapping from depth images. JSON keys are the field names (bounds as [x, y, z] arrays,
// enums by their names); unknown keys are errors.
struct MappingConfig {
  MapLayout layout = MapLayout::k2d;               // "2d" (flight band) or "3d" (voxels)
  double resolution_m = 0.1;                       // cell edge length
  Eigen::Vector3d bounds_min_m{-5.0, -12.0, 0.0};  // map box min corner, world (z: 3d only)
  Eigen::Vector3d bounds_max_m{35.0, 12.0, 4.0};   // map box max corner, world (z: 3d only)
  double band_min_z_m = 1.5;    // 2d: returns with z in [band_min_z_m, band_max_z_m] are hits,
  double band_max_z_m = 2.5;    //     and rays clear cells only while inside this band
  int pixel_stride = 2;         // integrate every pixel_stride-th pixel along u and along v
  double max_range_m = 6.0;     // ray length limit from the camera centre; farther returns and
                                // no-return pixels clear free space up to here, mark nothing
  double min_range_m = 0.05;    // returns closer than this are ignored (sensor blind zone)
  double hit_log_odds = 0.85;   // added to a cell that holds a return in a frame
  double miss_log_odds = -0.4;  // added to a cell a ray passes through (and no return in it)
  double min_log_odds = -2.0;   // clamp, so an obstacle that appears is seen quickly
  double max_log_odds = 3.5;    // clamp, so a seen obstacle survives a few misfires
  double occupied_threshold_log_odds = 0.2;  // occupied when log-odds > this (>= 0)
  double free_threshold_log_odds = -0.2;     // free when log-odds < this (<= 0); else unknown
  UnknownPolicy unknown_policy = UnknownPolicy::kFree;  // see UnknownPolicy
  double esdf_max_distance_m = 2.0;   // ESDF truncation (|distance| capped); 0: untruncated
  bool esdf_half_cell_shift = false;  // see mapping/esdf.h

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("layout", &layout, MapLayoutNames());
    a->Visit("resolution_m", &resolution_m, Positive());
    a->Visit("bounds_min_m", &bounds_min_m);
    a->Visit("bounds_max_m", &bounds_max_m);
    a->Visit("band_min_z_m", &band_min_z_m);
    a->Visit("band_max_z_m", &band_max_z_m);
    a->Visit("pixel_stride", &pixel_stride, AtLeast{1});
    a->Visit("max_range_m", &max_range_m, Positive());
    a->Visit("min_range_m", &min_range_m, NonNegative());
    a->Visit("hit_log_odds", &hit_log_odds, Positive());
    a->Visit("miss_log_odds", &miss_log_odds);
    a->Visit("min_log_odds", &min_log_odds);
    a->Visit("max_log_odds", &max_log_odds);
    a->Visit("occupied_threshold_log_odds", &occupied_threshold_log_odds, NonNegative());
    a->Visit("free_threshold_log_odds", &free_threshold_log_odds);
    a->Visit("unknown_policy", &unknown_policy, UnknownPolicyNames());
    a->Visit("esdf_max_distance_m", &esdf_max_distance_m, NonNegative());
    a->Visit("esdf_half_cell_shift", &esdf_half_cell_shift);
  }
  // Throws InputError naming the offending field and value.
  void Validate() const;
  // The grid the bounds and resolution give (2d: one layer, origin z = band_min_z_m).
  GridGeometry Geometry() const;
  EsdfOptions Esdf() const;
};

// Strict: every key optional (defaults above), unknown keys and bad values are InputErrors of
// the form "<source>: <key>: expected ..., got ...".
MappingConfig MappingConfigFromJson(const nlohmann::json& json, const std::string& source);
nlohmann::json ToJson(const MappingConfig& config);

}  // namespace warmstart::mapping
