#include "worlds/scene_generator.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/fnv1a.h"
#include "common/json_reader.h"
#include "common/math_constants.h"
#include "common/random.h"

namespace warmstart::worlds {
namespace {

constexpr int kTriesPerObstacle = 2000;
constexpr int kLayoutAttempts = 20;

enum class Family { kPoles, kForest, kBricks };

struct RandomScene {
  const char* name;
  int count;
  double width_min_m, width_max_m;
};
constexpr RandomScene kRandomScenes[] = {{"random-4", 14, 0.8, 1.0}, {"random-5", 15, 0.5, 1.0},
                                         {"random-6", 16, 0.5, 0.8}, {"random-7", 18, 0.5, 0.8},
                                         {"random-8", 20, 0.5, 0.8}, {"random-9", 24, 0.5, 0.6}};

Family FamilyOf(const std::string& scene_name) {
  if (scene_name == "forest") return Family::kForest;
  if (scene_name == "bricks") return Family::kBricks;
  return Family::kPoles;
}

std::string Format(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// One obstacle of the family, footprint centred at xy.
Obstacle MakeObstacle(Family family, const SceneParameters& params, const Eigen::Vector2d& xy,
                      std::mt19937_64& rng) {
  switch (family) {
    case Family::kForest: {
      TreeObstacle t;
      t.base = Eigen::Vector3d(xy.x(), xy.y(), 0);
      t.height = UniformReal(rng, params.height_min_m, params.height_max_m);
      t.crown_radius = 0.5 * UniformReal(rng, params.width_min_m, params.width_max_m);
      t.trunk_radius = std::min(UniformReal(rng, 0.15, 0.25), t.crown_radius);
      return t;
    }
    case Family::kBricks: {
      static constexpr double kYawsDeg[] = {0, 43, 90, 111};
      BoxObstacle b;
      double thickness = UniformReal(rng, params.width_min_m, params.width_max_m);
      b.size = Eigen::Vector3d(3.0, thickness, 3.0);
      b.center = Eigen::Vector3d(xy.x(), xy.y(), 1.5);
      b.yaw_rad = kYawsDeg[UniformIndex(rng, 4)] * kPi / 180.0;
      return b;
    }
    case Family::kPoles:
      break;
  }
  double width = UniformReal(rng, params.width_min_m, params.width_max_m);
  double height = UniformReal(rng, params.height_min_m, params.height_max_m);
  if (UniformIndex(rng, 2) == 0) {
    BoxObstacle b;
    b.size = Eigen::Vector3d(width, width, height);
    b.center = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height);
    b.yaw_rad = UniformReal(rng, 0.0, 0.5 * kPi);
    return b;
  }
  CylinderObstacle c;
  c.radius = 0.5 * width;
  c.height = height;
  c.center = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height);
  return c;
}

// The error for obstacles that do not fit; `why` leads up to most_placed.
InputError CannotPlace(const std::string& scene_name, const SceneParameters& params,
                       int most_placed, const std::string& why) {
  const Region2d& r = params.region;
  return InputError("scene \"" + scene_name + "\": cannot place " + std::to_string(params.count) +
                    " obstacles of width " + Format(params.width_min_m) + "-" +
                    Format(params.width_max_m) + " m with min spacing " +
                    Format(params.min_spacing_m) + " m in x " + Format(r.x_min_m) + ".." +
                    Format(r.x_max_m) + ", y " + Format(r.y_min_m) + ".." + Format(r.y_max_m) +
                    " (" + why + std::to_string(most_placed) + ")");
}

// Packing bound: discs of diameter (width + spacing) around the centres are disjoint and lie
// in the region grown by half that diameter.
void CheckPackingBound(const std::string& scene_name, const SceneParameters& params) {
  const Region2d& r = params.region;
  const double disc_m = params.width_min_m + params.min_spacing_m;
  const double area_m2 = (r.x_max_m - r.x_min_m + disc_m) * (r.y_max_m - r.y_min_m + disc_m);
  if (params.count * kPi * 0.25 * disc_m * disc_m > area_m2) {
    throw CannotPlace(scene_name, params,
                      static_cast<int>(area_m2 / (kPi * 0.25 * disc_m * disc_m)),
                      "by area, at most ");
  }
}

bool ClearOfStartAndGoal(const Footprint& f, const World& world) {
  return SignedDistance(f, world.start.head<2>()) >= kStartGoalClearanceM &&
         SignedDistance(f, world.goal.head<2>()) >= kStartGoalClearanceM;
}

bool SpacedFromAll(const Footprint& f, const std::vector<Footprint>& footprints,
                   double min_spacing_m) {
  for (const auto& other : footprints) {
    if (Gap(f, other) < min_spacing_m) return false;
  }
  return true;
}

// One layout attempt: replaces the world's obstacles by params.count new ones, each at the first
// of kTriesPerObstacle random spots clear of the start, the goal and the others; false when an
// obstacle finds no such spot.
bool TryLayout(Family family, const SceneParameters& params, std::mt19937_64& rng, World* world) {
  const Region2d& r = params.region;
  world->obstacles.clear();
  std::vector<Footprint> footprints;
  bool stuck = false;
  while (static_cast<int>(world->obstacles.size()) < params.count && !stuck) {
    stuck = true;
    for (int t = 0; t < kTriesPerObstacle; ++t) {
      Eigen::Vector2d xy(UniformReal(rng, r.x_min_m, r.x_max_m),
                         UniformReal(rng, r.y_min_m, r.y_max_m));
      Obstacle candidate = MakeObstacle(family, params, xy, rng);
      Footprint f = FootprintOf(candidate);
      if (!ClearOfStartAndGoal(f, *world)) continue;
      if (!SpacedFromAll(f, footprints, params.min_spacing_m)) continue;
      world->obstacles.push_back(candidate);
      footprints.push_back(f);
      stuck = false;
      break;
    }
  }
  return !stuck;
}

// Bounds: the start, the goal, the region and every obstacle, with a margin; from the ground up.
void SetBounds(const Region2d& r, World* world) {
  Eigen::Vector3d lo = world->start.cwiseMin(world->goal);
  Eigen::Vector3d hi = world->start.cwiseMax(world->goal);
  lo.x() = std::min(lo.x(), r.x_min_m);
  hi.x() = std::max(hi.x(), r.x_max_m);
  lo.y() = std::min(lo.y(), r.y_min_m);
  hi.y() = std::max(hi.y(), r.y_max_m);
  for (const auto& o : world->obstacles) {
    AlignedBox b = BoundingBox(o);
    lo = lo.cwiseMin(b.min);
    hi = hi.cwiseMax(b.max);
  }
  const double kMarginM = 2.0;
  // Whole metres, so that map grids of common resolutions align with the bounds.
  world->bounds.min =
      Eigen::Vector3d(std::floor(lo.x() - kMarginM), std::floor(lo.y() - kMarginM), 0.0);
  world->bounds.max = Eigen::Vector3d(std::ceil(hi.x() + kMarginM), std::ceil(hi.y() + kMarginM),
                                      std::ceil(std::max(hi.z(), 4.0) + 1.0));
}

}  // namespace

double UniformReal(std::mt19937_64& rng, double lo, double hi) {
  // 53 random bits -> [0, 1).
  double unit = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * unit;
}

int UniformIndex(std::mt19937_64& rng, int n) {
  return static_cast<int>(rng() % static_cast<uint64_t>(n));
}

std::vector<SceneInfo> SceneNames() {
  std::vector<SceneInfo> out = {
      {"poles", "scene 1: 13 boxes 1x1 m and cylinders r 0.5 m, 3.4-6.3 m tall, x 3..22, y -5..3"},
      {"forest", "scene 2: 14 pine trees (trunk + cone crown), x 5..25, y -7..7"},
      {"bricks", "scene 3: 23 boxes 3x1x3 m at yaws 0/43/90/111 deg, x 3..28, y -9..7"}};
  for (const auto& s : kRandomScenes) {
    out.push_back({s.name, std::to_string(s.count) + " random poles, widths " +
                               Format(s.width_min_m) + "-" + Format(s.width_max_m) +
                               " m, x 3..27, y -5..5, spacing 1.8 m"});
  }
  return out;
}

bool IsSceneName(const std::string& scene_name) {
  for (const auto& s : SceneNames()) {
    if (s.name == scene_name) return true;
  }
  return false;
}

std::string UnknownScene(const std::string& scene_name) {
  std::string names;
  std::vector<std::string> known;
  for (const auto& s : SceneNames()) {
    names += (names.empty() ? "" : ", ") + s.name;
    known.push_back(s.name);
  }
  return "unknown scene \"" + scene_name + "\"" + DidYouMean(scene_name, known) +
         " (known scenes: " + names + ")";
}

namespace {

// The parameters of a scene before overrides; InputError for an unknown name.
SceneParameters DefaultSceneParameters(const std::string& scene_name) {
  SceneParameters p;
  if (scene_name == "poles") {
    p.count = 13;
    p.width_min_m = p.width_max_m = 1.0;
    p.region = {3, 22, -5, 3};
    p.min_spacing_m = 1.5;
  } else if (scene_name == "forest") {
    p.count = 14;
    p.width_min_m = 1.8;  // crown diameter
    p.width_max_m = 2.8;
    p.region = {5, 25, -7, 7};
    p.min_spacing_m = 1.2;
    p.height_min_m = 4.5;
    p.height_max_m = 7.0;
  } else if (scene_name == "bricks") {
    p.count = 23;
    p.width_min_m = p.width_max_m = 1.0;  // brick thickness; length and height are 3 m
    p.region = {3, 28, -9, 7};
    p.min_spacing_m = 1.0;
    p.height_min_m = p.height_max_m = 3.0;
  } else {
    bool found = false;
    for (const auto& s : kRandomScenes) {
      if (scene_name != s.name) continue;
      found = true;
      p.count = s.count;
      p.width_min_m = s.width_min_m;
      p.width_max_m = s.width_max_m;
      p.region = {3, 27, -5, 5};
      p.min_spacing_m = 1.8;
    }
    if (!found) {
      throw InputError(UnknownScene(scene_name));
    }
  }
  return p;
}

// Applies `overrides` to *params, checking each; InputError naming the scene and the field.
void ApplySceneOverrides(const std::string& scene_name, const SceneOverrides& overrides,
                         SceneParameters* params) {
  SceneParameters& p = *params;
  const std::string where = "scene \"" + scene_name + "\": ";
  if (overrides.count) {
    if (*overrides.count < 0) {
      throw InputError(where + "count: expected an integer >= 0, got " +
                       std::to_string(*overrides.count));
    }
    p.count = *overrides.count;
  }
  if (overrides.width_range_m) {
    auto [lo, hi] = *overrides.width_range_m;
    if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi)) {
      throw InputError(where + "width range: expected 0 < min <= max, got [" + Format(lo) + ", " +
                       Format(hi) + "]");
    }
    p.width_min_m = lo;
    p.width_max_m = hi;
  }
  if (overrides.region) {
    const Region2d& r = *overrides.region;
    if (!(r.x_max_m >= r.x_min_m) || !(r.y_max_m >= r.y_min_m) || !std::isfinite(r.x_min_m) ||
        !std::isfinite(r.x_max_m) || !std::isfinite(r.y_min_m) || !std::isfinite(r.y_max_m)) {
      throw InputError(where + "region: expected finite x_min <= x_max and y_min <= y_max, got x " +
                       Format(r.x_min_m) + ".." + Format(r.x_max_m) + ", y " + Format(r.y_min_m) +
                       ".." + Format(r.y_max_m));
    }
    p.region = r;
  }
  if (overrides.min_spacing_m) {
    if (!(*overrides.min_spacing_m >= 0) || !std::isfinite(*overrides.min_spacing_m)) {
      throw InputError(where + "min spacing: expected a finite number >= 0, got " +
                       Format(*overrides.min_spacing_m));
    }
    p.min_spacing_m = *overrides.min_spacing_m;
  }
}

}  // namespace

SceneParameters ResolveSceneParameters(const std::string& scene_name,
                                       const SceneOverrides& overrides) {
  SceneParameters p = DefaultSceneParameters(scene_name);
  ApplySceneOverrides(scene_name, overrides, &p);
  return p;
}

uint64_t SceneStreamSeed(const std::string& scene_name, uint64_t world_seed) {
  // FNV-1a of "name\0seed" (decimal), then a splitmix64 finaliser so that neighbouring seeds
  // give unrelated generator states.
  return SplitMix64Finalize(
      Fnv1a64(scene_name + std::string(1, '\0') + std::to_string(world_seed)));
}

World GenerateScene(const std::string& scene_name, uint64_t seed, const SceneOverrides& overrides) {
  const SceneParameters params = ResolveSceneParameters(scene_name, overrides);
  const Family family = FamilyOf(scene_name);
  World world;
  world.name = scene_name + "-seed-" + std::to_string(seed);
  world.start = Eigen::Vector3d(0, 0, 2);
  world.goal = Eigen::Vector3d(30, 0, 2);

  std::mt19937_64 rng(SceneStreamSeed(scene_name, seed));
  CheckPackingBound(scene_name, params);
  bool placed_all = false;
  int most_placed = 0;
  for (int attempt = 0; attempt < kLayoutAttempts && !placed_all; ++attempt) {
    placed_all = TryLayout(family, params, rng, &world);
    most_placed = std::max(most_placed, static_cast<int>(world.obstacles.size()));
  }
  if (!placed_all) {
    throw CannotPlace(
        scene_name, params, most_placed,
        "at most this many fit in " + std::to_string(kLayoutAttempts) + " attempts: ");
  }
  SetBounds(params.region, &world);
  return world;
}

}  // namespace warmstart::worlds
