#pragma once

// Procedural scene generators. Every scene is a pure function of (scene name, seed, overrides):
// the same inputs give a byte-identical world on every platform (std::mt19937_64 plus our own
// uniform and choice functions; no std::*_distribution).

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "worlds/world.h"

namespace warmstart::worlds {

// Rectangle on the ground, metres.
struct Region2d {
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
};

// Optional changes to a scene family's parameters, for making new families. As JSON (a sweep
// scene's "overrides"): {"count": n, "width_range_m": [min, max], "region": [x_min, x_max, y_min,
// y_max], "min_spacing_m": d}, every key optional; ResolveSceneParameters checks the values.
struct SceneOverrides {
  std::optional<int> count;                                // number of obstacles
  std::optional<std::pair<double, double>> width_range_m;  // footprint width [min, max]
  std::optional<Region2d> region;                          // where obstacle centres are drawn
  std::optional<double> min_spacing_m;                     // minimum gap between footprints

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("count", &count);
    a->Visit("width_range_m", &width_range_m);
    std::optional<std::array<double, 4>> corners;  // the region as [x_min, x_max, y_min, y_max]
    if (region) corners = {{region->x_min_m, region->x_max_m, region->y_min_m, region->y_max_m}};
    a->Visit("region", &corners);
    if (corners) region = Region2d{(*corners)[0], (*corners)[1], (*corners)[2], (*corners)[3]};
    a->Visit("min_spacing_m", &min_spacing_m);
  }
};

// The parameters a generator runs with (a family's defaults with the overrides applied).
struct SceneParameters {
  int count = 0;
  double width_min_m = 0, width_max_m = 0;
  Region2d region;
  double min_spacing_m = 0;
  double height_min_m = 3.4, height_max_m = 6.3;
};

struct SceneInfo {
  std::string name;
  std::string description;  // one line
};

// All scene names, in order, with a one-line description each.
std::vector<SceneInfo> SceneNames();
bool IsSceneName(const std::string& scene_name);
// The error for a scene name no generator has: the near misses and the known names.
std::string UnknownScene(const std::string& scene_name);

// Defaults of a family with `overrides` applied; InputError for an unknown scene or an invalid
// override (count < 0, width <= 0 or min > max, empty region, spacing < 0).
SceneParameters ResolveSceneParameters(const std::string& scene_name,
                                       const SceneOverrides& overrides = {});

// Generates a scene:
//   poles     scene 1: 13 boxes (1 x 1 m) and cylinders (r 0.5 m), 3.4-6.3 m tall,
//             centres in x 3..22, y -5..3, gaps >= 1.5 m
//   forest    scene 2: 14 pine trees (crown radius 0.9-1.4 m, 4.5-7 m tall), centres in
//             x 5..25, y -7..7, gaps >= 1.2 m between crown footprints
//   bricks    scene 3: 23 boxes 3 x 1 x 3 m at yaws 0, 43, 90, 111 deg, centres in x 3..28,
//             y -9..7, gaps >= 1.0 m
//   random-4 .. random-9: the paper's random scenes: 14, 15, 16, 18, 20, 24 poles (boxes and
//             cylinders, 3.4-6.3 m tall) of widths [0.8,1.0], [0.5,1.0], [0.5,0.8], [0.5,0.8],
//             [0.5,0.8], [0.5,0.6] m, centres in x 3..27, y -5..5, gaps >= 1.8 m.
// Every scene: start (0, 0, 2), goal (30, 0, 2), no footprint within 1.5 m of either (horizontal).
// Obstacles are placed one by one by rejection sampling; a request that cannot be met after a
// bounded number of tries is an InputError.
// The generator state of a scene: each scene draws from its own stream, seeded by a hash of
// (scene name, world seed), so two scenes with the same world seed are independent worlds.
// (Before world generator 2 the stream was seeded by the world seed alone, and scenes of one
// family shared obstacles.)
uint64_t SceneStreamSeed(const std::string& scene_name, uint64_t world_seed);
inline constexpr int kWorldGeneratorVersion = 2;  // part of every sweep's config hash

World GenerateScene(const std::string& scene_name, uint64_t seed,
                    const SceneOverrides& overrides = {});

// Deterministic random numbers, identical across standard libraries.
double UniformReal(std::mt19937_64& rng, double lo, double hi);  // [lo, hi)
int UniformIndex(std::mt19937_64& rng, int n);                   // {0, ..., n-1}

inline constexpr double kStartGoalClearanceM = 1.5;

}  // namespace warmstart::worlds
