#include "mapping/mapping_config.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"

namespace warmstart::mapping {
namespace {

[[noreturn]] void Bad(const std::string& field, const std::string& expected, double got) {
  std::ostringstream s;
  s << "MappingConfig: " << field << ": expected " << expected << ", got " << got;
  throw InputError(s.str());
}

}  // namespace

const EnumNames<UnknownPolicy>& UnknownPolicyNames() {
  static const EnumNames<UnknownPolicy> names = {
      {UnknownPolicy::kFree, "free"},
      {UnknownPolicy::kOccupied, "occupied"},
      {UnknownPolicy::kOptimisticWithinView, "optimistic-within-view"}};
  return names;
}

const EnumNames<MapLayout>& MapLayoutNames() {
  static const EnumNames<MapLayout> names = {{MapLayout::k2d, "2d"}, {MapLayout::k3d, "3d"}};
  return names;
}

std::string_view UnknownPolicyName(UnknownPolicy policy) {
  return UnknownPolicyNames().Name(policy);
}

UnknownPolicy ParseUnknownPolicy(const std::string& name) {
  if (const auto policy = UnknownPolicyNames().Find(name)) return *policy;
  throw InputError(
      "unknown_policy: expected one of \"free\", \"occupied\", "
      "\"optimistic-within-view\", got \"" +
      name + "\"");
}

std::string_view MapLayoutName(MapLayout layout) { return MapLayoutNames().Name(layout); }

void MappingConfig::Validate() const {
  if (!(resolution_m > 0) || !std::isfinite(resolution_m)) {
    Bad("resolution_m", "a number > 0", resolution_m);
  }
  for (int a = 0; a < (layout == MapLayout::k2d ? 2 : 3); ++a) {
    if (!(bounds_max_m[a] - bounds_min_m[a] >= resolution_m)) {
      Bad("bounds_max_m", "each bound >= bounds_min_m + resolution_m", bounds_max_m[a]);
    }
  }
  double cells = 1;  // the ray casting indexes cells in 32 bits (mapping/row_ray_ends.h)
  for (int a = 0; a < (layout == MapLayout::k2d ? 2 : 3); ++a) {
    cells *= std::ceil((bounds_max_m[a] - bounds_min_m[a]) / resolution_m);
  }
  if (!(cells <= double{1 << 30})) {
    Bad("resolution_m", "a grid of at most 2^30 cells over the bounds", resolution_m);
  }
  if (layout == MapLayout::k2d && !(band_max_z_m > band_min_z_m)) {
    Bad("band_max_z_m", "a number > band_min_z_m", band_max_z_m);
  }
  if (pixel_stride < 1) Bad("pixel_stride", "an integer >= 1", pixel_stride);
  if (!(max_range_m > 0) || !std::isfinite(max_range_m)) {
    Bad("max_range_m", "a number > 0", max_range_m);
  }
  if (!(min_range_m >= 0) || !(min_range_m < max_range_m)) {
    Bad("min_range_m", "a number in [0, max_range_m)", min_range_m);
  }
  if (!(hit_log_odds > 0)) Bad("hit_log_odds", "a number > 0", hit_log_odds);
  if (!(miss_log_odds < 0)) Bad("miss_log_odds", "a number < 0", miss_log_odds);
  if (!(occupied_threshold_log_odds >= 0)) {
    Bad("occupied_threshold_log_odds", "a number >= 0", occupied_threshold_log_odds);
  }
  if (!(free_threshold_log_odds <= 0)) {
    Bad("free_threshold_log_odds", "a number <= 0", free_threshold_log_odds);
  }
  if (!(max_log_odds > occupied_threshold_log_odds)) {
    Bad("max_log_odds", "a number > occupied_threshold_log_odds", max_log_odds);
  }
  if (!(min_log_odds < free_threshold_log_odds)) {
    Bad("min_log_odds", "a number < free_threshold_log_odds", min_log_odds);
  }
  if (!(esdf_max_distance_m >= 0) || !std::isfinite(esdf_max_distance_m)) {
    Bad("esdf_max_distance_m", "a number >= 0", esdf_max_distance_m);
  }
}

GridGeometry MappingConfig::Geometry() const {
  GridGeometry g;
  g.resolution_m = resolution_m;
  g.origin_m = bounds_min_m;
  const Eigen::Vector3d extent = (bounds_max_m - bounds_min_m) / resolution_m;
  for (int a = 0; a < 3; ++a) {
    // Round, tolerating floating-point noise: 40 m / 0.1 m is 400 cells, not 401.
    g.size_cells[a] = std::max(1, static_cast<int>(std::ceil(extent[a] - 1e-6)));
  }
  if (layout == MapLayout::k2d) {
    g.size_cells.z() = 1;
    g.origin_m.z() = band_min_z_m;
  }
  return g;
}

EsdfOptions MappingConfig::Esdf() const {
  EsdfOptions o;
  o.max_distance_m =
      esdf_max_distance_m > 0 ? esdf_max_distance_m : std::numeric_limits<double>::infinity();
  o.half_cell_shift = esdf_half_cell_shift;
  return o;
}

MappingConfig MappingConfigFromJson(const nlohmann::json& json, const std::string& source) {
  MappingConfig c;
  ApplyJsonAndValidate(json, source, &c);
  return c;
}

nlohmann::json ToJson(const MappingConfig& c) { return WriteJson(c); }

}  // namespace warmstart::mapping
