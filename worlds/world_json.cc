#include "worlds/world_json.h"

#include <filesystem>

#include "common/error.h"
#include "common/json_reader.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

Eigen::Vector3d PositiveVector3(JsonObjectReader& r, const std::string& key) {
  Eigen::Vector3d v = r.Vector3(key);
  if (!(v.array() > 0).all()) r.Fail(key, "3 numbers > 0", r.Raw(key));
  return v;
}

MeshObstacle MeshFromJson(JsonObjectReader& r, const std::string& source) {
  const std::string file = r.String("file");
  const Eigen::Vector3d scale = r.Has("scale") ? PositiveVector3(r, "scale") : Eigen::Vector3d::Ones();
  const Eigen::Vector3d position = r.Vector3("position");
  const Eigen::Vector3d rpy(r.Number("roll", 0.0), r.Number("pitch", 0.0), r.Number("yaw", 0.0));
  // Relative mesh paths are relative to the world file.
  const std::string base = std::filesystem::path(source).parent_path().string();
  try {
    return MakeMeshObstacle(file, base, scale, position, rpy);
  } catch (const InputError& e) {
    throw InputError(r.source() + ": " + r.KeyPath("file") + ": " + e.what());
  }
}

// The optional `roll`, `pitch` and `yaw` keys (radians, 0 when absent).
void ReadAttitude(JsonObjectReader& r, double* roll_rad, double* pitch_rad, double* yaw_rad) {
  *roll_rad = r.Number("roll", 0.0);
  *pitch_rad = r.Number("pitch", 0.0);
  *yaw_rad = r.Number("yaw", 0.0);
}

Obstacle ObstacleFromJson(JsonObjectReader& r, const std::string& source) {
  r.String("type");  // required
  std::string type = r.Choice("type", {"box", "cylinder", "tree", "sphere", "mesh"}, "");
  Obstacle out;
  if (type == "box") {
    BoxObstacle b;
    b.center = r.Vector3("center");
    b.size = PositiveVector3(r, "size");
    ReadAttitude(r, &b.roll_rad, &b.pitch_rad, &b.yaw_rad);
    out = b;
  } else if (type == "cylinder") {
    CylinderObstacle c;
    c.center = r.Vector3("center");
    c.radius = r.PositiveNumber("radius");
    c.height = r.PositiveNumber("height");
    ReadAttitude(r, &c.roll_rad, &c.pitch_rad, &c.yaw_rad);
    out = c;
  } else if (type == "tree") {
    TreeObstacle t;
    t.base = r.Vector3("base");
    t.trunk_radius = r.PositiveNumber("trunk_radius");
    t.height = r.PositiveNumber("height");
    t.crown_radius = r.PositiveNumber("crown_radius");
    out = t;
  } else if (type == "mesh") {
    out = MeshFromJson(r, source);
  } else {
    SphereObstacle s;
    s.center = r.Vector3("center");
    s.radius = r.PositiveNumber("radius");
    out = s;
  }
  r.ExpectNoUnknownKeys();
  return out;
}

}  // namespace

World WorldFromJson(const nlohmann::json& json, const std::string& source) {
  JsonObjectReader r(json, source);
  r.ExpectSchema(kWorldSchema);
  World world;
  world.name = r.String("name", "");
  world.start = r.Vector3("start");
  world.goal = r.Vector3("goal");
  {
    JsonObjectReader b = r.Object("bounds");
    world.bounds.min = b.Vector3("min");
    world.bounds.max = b.Vector3("max");
    if (!(world.bounds.min.array() <= world.bounds.max.array()).all()) {
      b.Fail("max", "each coordinate >= min", b.Raw("max"));
    }
    b.ExpectNoUnknownKeys();
  }
  for (auto& o : r.ObjectArray("obstacles")) world.obstacles.push_back(ObstacleFromJson(o, source));
  r.ExpectNoUnknownKeys();
  return world;
}

nlohmann::json ObstacleToJson(const Obstacle& obstacle) {
  nlohmann::json j;
  j["type"] = TypeName(obstacle);
  if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) {
    j["center"] = ToJson(b->center);
    j["size"] = ToJson(b->size);
    j["yaw"] = b->yaw_rad;
    if (!b->upright()) {
      j["roll"] = b->roll_rad;
      j["pitch"] = b->pitch_rad;
    }
  } else if (const auto* c = std::get_if<CylinderObstacle>(&obstacle)) {
    j["center"] = ToJson(c->center);
    j["radius"] = c->radius;
    j["height"] = c->height;
    if (!c->upright()) {
      j["roll"] = c->roll_rad;
      j["pitch"] = c->pitch_rad;
      j["yaw"] = c->yaw_rad;
    }
  } else if (const auto* t = std::get_if<TreeObstacle>(&obstacle)) {
    j["base"] = ToJson(t->base);
    j["trunk_radius"] = t->trunk_radius;
    j["height"] = t->height;
    j["crown_radius"] = t->crown_radius;
  } else if (const auto* s = std::get_if<SphereObstacle>(&obstacle)) {
    j["center"] = ToJson(s->center);
    j["radius"] = s->radius;
  } else if (const auto* m = std::get_if<MeshObstacle>(&obstacle)) {
    j["file"] = m->file;
    j["scale"] = ToJson(m->scale);
    j["position"] = ToJson(m->position);
    j["roll"] = m->roll_rad;
    j["pitch"] = m->pitch_rad;
    j["yaw"] = m->yaw_rad;
  }
  return j;
}

nlohmann::json WorldToJson(const World& world) {
  nlohmann::json j;
  j["schema"] = kWorldSchema;
  j["name"] = world.name;
  j["start"] = ToJson(world.start);
  j["goal"] = ToJson(world.goal);
  j["bounds"] = {{"min", ToJson(world.bounds.min)}, {"max", ToJson(world.bounds.max)}};
  j["obstacles"] = nlohmann::json::array();
  for (const auto& o : world.obstacles) j["obstacles"].push_back(ObstacleToJson(o));
  return j;
}

World LoadWorld(const std::string& path) { return WorldFromJson(ReadJsonFile(path), path); }

void SaveWorld(const World& world, const std::string& path) {
  // A world file reads its meshes relative to its own folder: point at the files that were read.
  namespace fs = std::filesystem;
  World saved = world;
  const fs::path folder = fs::absolute(path).parent_path();
  for (auto& obstacle : saved.obstacles) {
    auto* mesh = std::get_if<MeshObstacle>(&obstacle);
    if (mesh == nullptr || mesh->resolved_path.empty()) continue;
    mesh->file = fs::absolute(mesh->resolved_path).lexically_normal().lexically_relative(folder).string();
  }
  WriteJsonFile(path, WorldToJson(saved));
}

}  // namespace warmstart::worlds
