#pragma once

// Writing maps for inspection and reports (and reading the JSON back).
//
// JSON, schema "warmstart.map/1":
//   {"schema": "warmstart.map/1",
//    "geometry": {"origin_m": [x, y, z], "resolution_m": r, "size_cells": [nx, ny, nz]},
//    "cell_order": "index = i + nx * (j + ny * k)",
//    "unknown_policy": "free" | "occupied" | "optimistic-within-view" | "none",
//    "esdf": {"max_distance_m": d or null (untruncated), "half_cell_shift": bool},
//    "occupancy_codes": {"free": 0, "occupied": 1, "unknown": 2},
//    "occupancy": [code per cell], "obstacle": [0/1 per cell: the EDT input],
//    "distance_m": [signed distance per cell centre],
//    optional "frames_integrated", "stamp_s" (snapshots of an OccupancyMap)}
// PNG (8-bit RGB, libpng): one pixel block per cell of a z layer, image up = +y, right = +x.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "mapping/esdf.h"
#include "mapping/occupancy_map.h"

namespace warmstart::mapping {

inline constexpr char kMapSchema[] = "warmstart.map/1";

nlohmann::json MapToJson(const EsdfMap& map, std::string_view unknown_policy_name);
nlohmann::json MapToJson(const EsdfSnapshot& snapshot);
// Pretty-printed JSON as above; throws InputError when the file cannot be written.
void WriteJson(const EsdfMap& map, std::string_view unknown_policy_name, const std::string& path);
void WriteJson(const EsdfSnapshot& snapshot, const std::string& path);
// Strict reader of the JSON above (distances are recomputed from "obstacle" and "esdf").
EsdfMap MapFromJson(const nlohmann::json& json, const std::string& source);

enum class PngLayer {
  kOccupancy,  // gray levels: free 255 (white), unknown 128, occupied 0 (black)
  kEsdf,       // colormap: negative red (darker deeper), zero white, positive yellow -> blue
};

struct PngOptions {
  PngLayer layer = PngLayer::kOccupancy;  // what to draw
  double z_m = 2.0;                       // 3D maps: draw the layer of cells containing z_m
  double esdf_scale_m = 0.0;              // |distance| mapped to the colormap ends; 0: max |d|
  int pixels_per_cell = 1;                // each cell drawn as a square of this many pixels
};

// Throws InputError when the file cannot be written or the options are bad.
void WritePng(const EsdfMap& map, const std::string& path, const PngOptions& options = {});

}  // namespace warmstart::mapping
