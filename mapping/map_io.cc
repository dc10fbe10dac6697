#include "mapping/map_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "common/error.h"
#include "common/png_file.h"
#include "common/json_reader.h"

namespace warmstart::mapping {
namespace {

nlohmann::json GeometryToJson(const GridGeometry& g) {
  return {{"origin_m", warmstart::ToJson(g.origin_m)},
          {"resolution_m", g.resolution_m},
          {"size_cells", {g.size_cells.x(), g.size_cells.y(), g.size_cells.z()}}};
}

std::vector<uint8_t> ByteArray(JsonObjectReader* r, const std::string& key, int64_t n,
                               int max_value) {
  const nlohmann::json& a = r->Raw(key);
  if (!a.is_array() || static_cast<int64_t>(a.size()) != n) {
    r->Fail(key, "an array of " + std::to_string(n) + " integers",
            a.is_array() ? nlohmann::json(a.size()) : a);
  }
  std::vector<uint8_t> out(n);
  for (int64_t i = 0; i < n; ++i) {
    const nlohmann::json& v = a[i];
    if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() > max_value) {
      r->Fail(key + "[" + std::to_string(i) + "]",
              "an integer in [0, " + std::to_string(max_value) + "]", v);
    }
    out[i] = static_cast<uint8_t>(v.get<int>());
  }
  return out;
}

std::array<uint8_t, 3> EsdfColor(double d, double scale) {
  const double t = std::clamp(d / scale, -1.0, 1.0);
  auto byte = [](double x) {
    return static_cast<uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255));
  };
  if (t < 0) {  // white -> dark red
    const double s = -t;
    return {byte(1.0 - 0.6 * s), byte(1.0 - s), byte(1.0 - s)};
  }
  // white at 0, yellow near, blue far
  if (t < 0.25) {
    const double s = t / 0.25;
    return {byte(1.0), byte(1.0), byte(1.0 - s)};
  }
  const double s = (t - 0.25) / 0.75;
  return {byte(1.0 - s), byte(1.0 - 0.6 * s), byte(s)};
}

}  // namespace

nlohmann::json MapToJson(const EsdfMap& map, std::string_view unknown_policy_name) {
  const GridGeometry& g = map.geometry();
  nlohmann::json esdf = {{"half_cell_shift", map.options().half_cell_shift}};
  esdf["max_distance_m"] = std::isfinite(map.options().max_distance_m)
                               ? nlohmann::json(map.options().max_distance_m)
                               : nlohmann::json(nullptr);
  nlohmann::json j = {{"schema", kMapSchema},
                      {"geometry", GeometryToJson(g)},
                      {"cell_order", "index = i + nx * (j + ny * k)"},
                      {"unknown_policy", std::string(unknown_policy_name)},
                      {"esdf", esdf},
                      {"occupancy_codes", {{"free", 0}, {"occupied", 1}, {"unknown", 2}}}};
  j["occupancy"] = map.states();
  j["obstacle"] = map.obstacle();
  nlohmann::json d = nlohmann::json::array();
  d.get_ref<nlohmann::json::array_t&>().reserve(map.distances_m().size());
  for (const float v : map.distances_m()) d.push_back(static_cast<double>(v));
  j["distance_m"] = std::move(d);
  return j;
}

nlohmann::json MapToJson(const EsdfSnapshot& snapshot) {
  nlohmann::json j =
      MapToJson(static_cast<const EsdfMap&>(snapshot), snapshot.unknown_policy_name());
  j["frames_integrated"] = snapshot.frames_integrated();
  j["stamp_s"] = snapshot.stamp_s();
  return j;
}

void WriteJson(const EsdfMap& map, std::string_view unknown_policy_name, const std::string& path) {
  WriteJsonFile(path, MapToJson(map, unknown_policy_name));
}

void WriteJson(const EsdfSnapshot& snapshot, const std::string& path) {
  WriteJsonFile(path, MapToJson(snapshot));
}

EsdfMap MapFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  r.ExpectSchema(kMapSchema);
  JsonObjectReader gr = r.Object("geometry");
  GridGeometry g;
  g.origin_m = gr.Vector3("origin_m");
  g.resolution_m = gr.PositiveNumber("resolution_m");
  const Eigen::VectorXd size = gr.Vector("size_cells", 3);
  for (int a = 0; a < 3; ++a) {
    if (size[a] < 1 || size[a] != std::floor(size[a])) {
      gr.Fail("size_cells", "three integers >= 1", gr.json().at("size_cells"));
    }
    g.size_cells[a] = static_cast<int>(size[a]);
  }
  gr.ExpectNoUnknownKeys();
  r.String("cell_order", "");
  r.String("unknown_policy", "none");
  EsdfOptions options;
  if (r.Has("esdf")) {
    JsonObjectReader er = r.Object("esdf");
    options.half_cell_shift = er.Bool("half_cell_shift", false);
    if (er.Has("max_distance_m") && !er.json().at("max_distance_m").is_null()) {
      options.max_distance_m = er.PositiveNumber("max_distance_m");
    } else if (er.Has("max_distance_m")) {
      er.Raw("max_distance_m");
    }
    er.ExpectNoUnknownKeys();
  }
  if (r.Has("occupancy_codes")) r.Raw("occupancy_codes");
  std::vector<uint8_t> states = ByteArray(&r, "occupancy", g.num_cells(), 2);
  std::vector<uint8_t> obstacle = ByteArray(&r, "obstacle", g.num_cells(), 1);
  if (r.Has("distance_m")) r.Raw("distance_m");
  if (r.Has("frames_integrated")) r.Integer("frames_integrated");
  if (r.Has("stamp_s")) r.Number("stamp_s");
  r.ExpectNoUnknownKeys();
  return EsdfMap(g, std::move(states), std::move(obstacle), options);
}

void WritePng(const EsdfMap& map, const std::string& path, const PngOptions& options) {
  if (options.pixels_per_cell < 1) {
    throw InputError("WritePng: pixels_per_cell: expected an integer >= 1, got " +
                     std::to_string(options.pixels_per_cell));
  }
  const GridGeometry& g = map.geometry();
  int k = 0;
  if (!g.is_2d()) {
    k = static_cast<int>(std::floor((options.z_m - g.origin_m.z()) / g.resolution_m));
    if (k < 0 || k >= g.size_cells.z()) {
      std::ostringstream s;
      s << "WritePng: z_m: expected a height inside the map [" << g.origin_m.z() << ", "
        << g.origin_m.z() + g.size_cells.z() * g.resolution_m << "), got " << options.z_m;
      throw InputError(s.str());
    }
  }
  const int nx = g.size_cells.x(), ny = g.size_cells.y(), ppc = options.pixels_per_cell;
  double scale = options.esdf_scale_m;
  if (!(scale > 0)) {
    scale = 0;
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        scale = std::max(scale, std::abs(double{map.DistanceAtCell(g.Index(i, j, k))}));
      }
    }
    if (!(scale > 0)) scale = 1.0;
  }
  const int width = nx * ppc, height = ny * ppc;
  std::vector<uint8_t> rgb(static_cast<size_t>(width) * height * 3);
  for (int row = 0; row < height; ++row) {
    const int j = ny - 1 - row / ppc;
    for (int col = 0; col < width; ++col) {
      const int64_t index = g.Index(col / ppc, j, k);
      std::array<uint8_t, 3> c;
      if (options.layer == PngLayer::kOccupancy) {
        const Occupancy s = map.StateAtCell(index);
        const uint8_t gray = s == Occupancy::kFree ? 255 : s == Occupancy::kUnknown ? 128 : 0;
        c = {gray, gray, gray};
      } else {
        c = EsdfColor(map.DistanceAtCell(index), scale);
      }
      std::copy(c.begin(), c.end(), rgb.begin() + (static_cast<size_t>(row) * width + col) * 3);
    }
  }

  WritePngFile(path, width, height, PngPixels::kRgb8, rgb);
}

}  // namespace warmstart::mapping
