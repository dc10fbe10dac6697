#include "worlds/sdf_import.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sdf/Collision.hh>
#include <sdf/Element.hh>
#include <sdf/Link.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Root.hh>
#include <sdf/SemanticPose.hh>
#include <sdf/World.hh>

#include "common/error.h"
#include "worlds/sdf_geometry.h"
#include "worlds/sdf_paths.h"
#include "worlds/sdf_state.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

class Importer {
 public:
  Importer(SdfImportResult* result, std::string world_path,
           std::vector<ModelSearchDirectory> search)
      : result_(result), world_path_(std::move(world_path)), search_(std::move(search)) {}

  // `T_world_parent`: the pose of the world (identity) or of the parent model; `state`: what the
  // saved state says about this model, or null.
  void AddModel(const sdf::Model& model, const Eigen::Isometry3d& T_world_parent,
                const ModelState* state, const std::string& prefix) {
    const std::string name = prefix + model.Name();
    Eigen::Isometry3d T_world_model =
        T_world_parent * Resolve(model.SemanticPose(), model.RawPose(), "model " + name);
    if (state && state->T_world_model) T_world_model = *state->T_world_model;
    const Eigen::Vector3d scale = state ? state->scale : Eigen::Vector3d::Ones();
    for (uint64_t i = 0; i < model.LinkCount(); ++i) {
      const sdf::Link* link = model.LinkByIndex(i);
      const std::string link_name = name + "::" + link->Name();
      Eigen::Isometry3d T_world_link;
      const Eigen::Isometry3d* saved = nullptr;
      if (state) {
        auto it = state->T_world_link.find(link->Name());
        if (it != state->T_world_link.end()) saved = &it->second;
      }
      if (saved) {
        T_world_link = *saved;
      } else {
        T_world_link =
            T_world_model *
            ScaleTranslation(Resolve(link->SemanticPose(), link->RawPose(), "link " + link_name),
                             scale);
      }
      for (uint64_t c = 0; c < link->CollisionCount(); ++c) {
        const sdf::Collision* collision = link->CollisionByIndex(c);
        const std::string where = link_name + "::" + collision->Name();
        const Eigen::Isometry3d T_link_collision = ScaleTranslation(
            Resolve(collision->SemanticPose(), collision->RawPose(), "collision " + where), scale);
        AddCollision(*collision, T_world_link * T_link_collision, scale, where);
      }
    }
    if (state) {
      for (const auto& [link, T] : state->T_world_link) {
        if (model.LinkNameExists(link)) continue;
        result_->warnings.push_back("saved <state>: link " + name + "::" + link +
                                    " is not in the world: ignored");
      }
    }
    // The scale of a model applies to its own links only (as in Gazebo classic); nested models
    // move with it rigidly unless the state places them.
    for (uint64_t i = 0; i < model.ModelCount(); ++i) {
      const sdf::Model* nested = model.ModelByIndex(i);
      const ModelState* nested_state = nullptr;
      if (state) {
        auto it = state->models.find(nested->Name());
        if (it != state->models.end()) nested_state = &it->second;
      }
      AddModel(*nested, T_world_model, nested_state, name + "::");
    }
    if (state) {
      for (const auto& [nested, unused] : state->models) {
        if (model.ModelNameExists(nested)) continue;
        result_->warnings.push_back("saved <state>: model " + name + "::" + nested +
                                    " is not in the world: ignored");
      }
    }
  }

 private:
  // The pose of a frame in its default resolve-to frame (the parent's), through libsdformat's
  // pose graph; the raw pose, with a warning, when the graph cannot resolve it.
  Eigen::Isometry3d Resolve(const sdf::SemanticPose& semantic, const ignition::math::Pose3d& raw,
                            const std::string& what) {
    ignition::math::Pose3d pose = raw;
    const sdf::Errors errors = semantic.Resolve(pose);
    if (!errors.empty()) {
      result_->warnings.push_back(what + ": pose not resolved (" + errors.front().Message() +
                                  "); its raw <pose> is used");
      return ToEigen(raw);
    }
    return ToEigen(pose);
  }

  void Warn(const std::string& where, const std::string& what) {
    result_->warnings.push_back("model " + where + ": " + what + " skipped");
  }

  void Note(const std::string& where, const std::string& what) {
    result_->warnings.push_back("model " + where + ": " + what);
  }


  void AddCollision(const sdf::Collision& collision, const Eigen::Isometry3d& T,
                    const Eigen::Vector3d& scale, const std::string& where) {
    const sdf::Geometry* geometry = collision.Geom();
    const sdf::GeometryType type = geometry->Type();
    const bool uniform_xy = std::abs(scale.x() - scale.y()) <= kScaleTolerance;
    const bool uniform = uniform_xy && std::abs(scale.y() - scale.z()) <= kScaleTolerance;
    if (type == sdf::GeometryType::BOX && geometry->BoxShape()) {
      result_->world.obstacles.push_back(BoxFromSdf(*geometry->BoxShape(), T, scale));
      return;
    }
    if (type == sdf::GeometryType::CYLINDER && geometry->CylinderShape()) {
      if (!uniform_xy) {
        Note(where, "cylinder scaled by (" + FormatVector(scale) +
                        "), x != y: radius scaled by the larger");
      }
      result_->world.obstacles.push_back(CylinderFromSdf(*geometry->CylinderShape(), T, scale));
      return;
    }
    if (type == sdf::GeometryType::SPHERE && geometry->SphereShape()) {
      if (!uniform) {
        Note(where, "sphere scaled non-uniformly (" + FormatVector(scale) +
                        "): radius scaled by the largest factor");
      }
      result_->world.obstacles.push_back(SphereFromSdf(*geometry->SphereShape(), T, scale));
      return;
    }
    if (type == sdf::GeometryType::PLANE && geometry->PlaneShape()) {
      // The ground is skipped by design, without a warning.
      if (!IsGroundPlane(*geometry->PlaneShape(), T)) Warn(where, "non-horizontal plane");
      return;
    }
    if (type == sdf::GeometryType::MESH && geometry->MeshShape()) {
      AddMesh(*geometry->MeshShape(), T, scale, where);
      return;
    }
    Warn(where, GeometryName(type) + " geometry");
  }

  void AddMesh(const sdf::Mesh& mesh, const Eigen::Isometry3d& T, const Eigen::Vector3d& scale,
               const std::string& where) {
    const std::string path = ResolveMeshUri(world_path_, mesh.Uri(), mesh.FilePath(), search_);
    if (!mesh.Submesh().empty()) {
      Note(where, "<submesh> " + mesh.Submesh() + " ignored: the whole mesh is used");
    }
    const auto s = mesh.Scale();
    const Eigen::Vector3d mesh_scale = scale.cwiseProduct(Eigen::Vector3d(s.X(), s.Y(), s.Z()));
    MeshObstacle m;
    try {
      m = MakeMeshObstacle(path, "", mesh_scale, T.translation(),
                           RollPitchYawFromRotation(T.rotation()));
    } catch (const InputError& e) {
      throw InputError(world_path_ + ": model " + where + ": mesh <uri> " + mesh.Uri() + ": " +
                       e.what());
    }
    const std::string warning = MeshTopologyWarning(m);
    if (!warning.empty()) Note(where, warning);
    result_->world.obstacles.push_back(std::move(m));
  }

  SdfImportResult* result_;
  std::string world_path_;
  std::vector<ModelSearchDirectory> search_;
};

void ComputeBounds(World* world) {
  Eigen::Vector3d lo = world->start.cwiseMin(world->goal);
  Eigen::Vector3d hi = world->start.cwiseMax(world->goal);
  for (const auto& o : world->obstacles) {
    AlignedBox b = BoundingBox(o);
    lo = lo.cwiseMin(b.min);
    hi = hi.cwiseMax(b.max);
  }
  world->bounds.min = Eigen::Vector3d(lo.x() - 2, lo.y() - 2, std::min(0.0, lo.z()));
  world->bounds.max = Eigen::Vector3d(hi.x() + 2, hi.y() + 2, std::max(hi.z(), 4.0) + 1.0);
}

}  // namespace

// libsdformat 12 terminates the process (std::stoi inside a noexcept path) on an <sdf version>
// that is not "MAJOR.MINOR": checked here first. Found by the sdf_import fuzz target.
void CheckSdfVersion(const std::string& path) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t tag = text.find("<sdf");
  if (tag == std::string::npos) return;
  const size_t end = text.find('>', tag);
  const size_t key = text.find("version", tag);
  if (key == std::string::npos || key > end) return;
  const size_t quote = text.find_first_of("\"'", key);
  if (quote == std::string::npos || quote > end) return;
  const size_t close = text.find(text[quote], quote + 1);
  if (close == std::string::npos) return;
  const std::string version = text.substr(quote + 1, close - quote - 1);
  const size_t dot = version.find('.');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 4 &&
           std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
  };
  if (dot == std::string::npos || !digits(version.substr(0, dot)) ||
      !digits(version.substr(dot + 1))) {
    throw InputError(path + ": <sdf version>: expected MAJOR.MINOR (e.g. 1.6), got \"" + version +
                     "\"");
  }
}

SdfImportResult ImportSdfWorld(const std::string& path, const SdfImportOptions& options) {
  CheckSdfVersion(path);
  const std::vector<ModelSearchDirectory> search = ModelSearchPath(options);
  sdf::ParserConfig config;
  for (const auto& d : search) config.AddURIPath(kModelScheme, d.directory);
  // libsdformat calls this when nothing else found a file; a model:// include it cannot find
  // would otherwise be dropped with an error the world still loads after.
  std::vector<std::string> not_found;
  config.SetFindCallback([&not_found](const std::string& uri) {
    if (uri.rfind(kModelScheme, 0) == 0 &&
        std::find(not_found.begin(), not_found.end(), uri) == not_found.end()) {
      not_found.push_back(uri);
    }
    return std::string();
  });
  sdf::Root root;
  const sdf::Errors errors = root.Load(path, config);
  if (!not_found.empty()) throw InputError(MissingModelMessage(path, not_found.front(), search));
  if (root.WorldCount() == 0) {
    std::string text = path + ": no SDFormat world could be loaded";
    for (const auto& e : errors) text += "; " + e.Message();
    throw InputError(text);
  }
  for (const auto& e : errors) {
    // An <include> of another kind (a file path) that libsdformat could not find.
    if (e.Code() == sdf::ErrorCode::URI_LOOKUP) {
      throw InputError(path + ": <include>: " + e.Message());
    }
  }
  SdfImportResult result;
  for (const auto& e : errors) result.warnings.push_back("sdformat: " + e.Message());
  const sdf::World* sdf_world = root.WorldByIndex(0);
  result.world.name = sdf_world->Name();
  const WorldState state =
      StateReader(path, &result.warnings).Read(sdf_world->Element(), sdf_world->Name());

  Importer importer(&result, path, search);
  for (uint64_t i = 0; i < sdf_world->ModelCount(); ++i) {
    const sdf::Model& model = *sdf_world->ModelByIndex(i);
    if (state.deleted.count(model.Name())) {
      result.warnings.push_back("model " + model.Name() +
                                ": removed by the saved state's <deletions>");
      continue;
    }
    auto it = state.models.find(model.Name());
    importer.AddModel(model, Eigen::Isometry3d::Identity(),
                      it == state.models.end() ? nullptr : &it->second, "");
  }
  for (const auto& [name, unused] : state.models) {
    if (!sdf_world->ModelNameExists(name) && !state.deleted.count(name)) {
      result.warnings.push_back("saved <state>: model " + name + " is not in the world: ignored");
    }
  }
  ComputeBounds(&result.world);
  return result;
}

}  // namespace warmstart::worlds
