#include "worlds/sdf_import.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cctype>
#include <iterator>
#include <fstream>
#include <map>
#include <optional>
#include <sdf/Box.hh>
#include <sdf/Collision.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Element.hh>
#include <sdf/Geometry.hh>
#include <sdf/Link.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Plane.hh>
#include <sdf/Root.hh>
#include <sdf/SemanticPose.hh>
#include <sdf/Sphere.hh>
#include <sdf/World.hh>
#include <set>
#include <sstream>

#include "common/error.h"
#include "worlds/triangle_mesh.h"

namespace warmstart::worlds {
namespace {

constexpr double kAxisTolerance = 1e-6;
constexpr double kScaleTolerance = 1e-9;
constexpr char kModelScheme[] = "model://";

Eigen::Isometry3d ToEigen(const ignition::math::Pose3d& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(pose.Pos().X(), pose.Pos().Y(), pose.Pos().Z());
  const auto& q = pose.Rot();
  T.linear() = Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix();
  return T;
}

std::string GeometryName(sdf::GeometryType type) {
  switch (type) {
    case sdf::GeometryType::EMPTY:
      return "empty";
    case sdf::GeometryType::BOX:
      return "box";
    case sdf::GeometryType::CYLINDER:
      return "cylinder";
    case sdf::GeometryType::PLANE:
      return "plane";
    case sdf::GeometryType::SPHERE:
      return "sphere";
    case sdf::GeometryType::MESH:
      return "mesh";
    case sdf::GeometryType::HEIGHTMAP:
      return "heightmap";
    case sdf::GeometryType::CAPSULE:
      return "capsule";
    case sdf::GeometryType::ELLIPSOID:
      return "ellipsoid";
  }
  return "unknown";
}

std::string FormatVector(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << v.x() << " " << v.y() << " " << v.z();
  return out.str();
}

// The entries of a colon-separated list of directories, empty ones dropped.
std::vector<std::string> SplitPathList(const char* list) {
  std::vector<std::string> out;
  if (list == nullptr) return out;
  std::stringstream in(list);
  std::string entry;
  while (std::getline(in, entry, ':')) {
    if (!entry.empty()) out.push_back(entry);
  }
  return out;
}

// ---- The saved <state> block ----------------------------------------------------------------

// What a <state> block says about one model (Gazebo classic's ModelState): poses in the world.
struct ModelState {
  std::optional<Eigen::Isometry3d> T_world_model;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::map<std::string, Eigen::Isometry3d> T_world_link;  // by link name
  std::map<std::string, ModelState> models;               // nested models, by name
};

struct WorldState {
  std::map<std::string, ModelState> models;  // top-level models, by name
  std::set<std::string> deleted;             // names in <deletions>
};

class StateReader {
 public:
  StateReader(std::string file, std::vector<std::string>* warnings)
      : file_(std::move(file)), warnings_(warnings) {}

  // The first <state> of the world element (Gazebo classic applies the first one only).
  WorldState Read(const sdf::ElementPtr& world_element, const std::string& world_name) {
    WorldState out;
    sdf::ElementPtr state = world_element ? world_element->FindElement("state") : nullptr;
    if (!state) return out;
    int count = 0;
    for (sdf::ElementPtr s = state; s; s = s->GetNextElement("state")) ++count;
    const std::string state_world = state->Get<std::string>("world_name");
    if (count > 1) {
      Warn(std::to_string(count) + " <state> blocks; only the first (world_name \"" + state_world +
           "\") is applied");
    }
    if (state_world != world_name) {
      Warn("<state world_name=\"" + state_world + "\"> applied to world \"" + world_name + "\"");
    }
    for (sdf::ElementPtr m = state->FindElement("model"); m; m = m->GetNextElement("model")) {
      const std::string name = m->Get<std::string>("name");
      out.models[name] = ReadModel(m, name);
    }
    if (sdf::ElementPtr deletions = state->FindElement("deletions")) {
      for (sdf::ElementPtr n = deletions->FindElement("name"); n; n = n->GetNextElement("name")) {
        out.deleted.insert(n->Get<std::string>());
      }
    }
    if (sdf::ElementPtr insertions = state->FindElement("insertions")) {
      std::string names;
      for (sdf::ElementPtr e = insertions->GetFirstElement(); e; e = e->GetNextElement()) {
        names += (names.empty() ? "" : ", ") + e->GetName() + " " + e->Get<std::string>("name");
      }
      Warn("<insertions> ignored (" + names + ")");
    }
    return out;
  }

 private:
  void Warn(const std::string& what) { warnings_->push_back("saved <state>: " + what); }

  ModelState ReadModel(const sdf::ElementPtr& element, const std::string& name) {
    ModelState state;
    state.T_world_model = Pose(element, "model " + name);
    if (element->HasElement("scale")) {
      const auto s = element->Get<ignition::math::Vector3d>("scale");
      state.scale = Eigen::Vector3d(s.X(), s.Y(), s.Z());
      if (!(state.scale.array() > 0).all() || !state.scale.allFinite()) {
        throw InputError(file_ + ": <state> model " + name +
                         ": <scale>: expected 3 numbers > 0, got " + FormatVector(state.scale));
      }
    }
    for (sdf::ElementPtr l = element->FindElement("link"); l; l = l->GetNextElement("link")) {
      const std::string link = l->Get<std::string>("name");
      if (auto T = Pose(l, "link " + name + "::" + link)) state.T_world_link[link] = *T;
    }
    for (sdf::ElementPtr m = element->FindElement("model"); m; m = m->GetNextElement("model")) {
      const std::string nested = m->Get<std::string>("name");
      state.models[nested] = ReadModel(m, name + "::" + nested);
    }
    return state;
  }

  // The <pose> child of a state element: a pose in the world frame.
  std::optional<Eigen::Isometry3d> Pose(const sdf::ElementPtr& element, const std::string& what) {
    sdf::ElementPtr pose = element->FindElement("pose");
    if (!pose) return std::nullopt;
    const std::string relative_to = pose->Get<std::string>("relative_to");
    if (!relative_to.empty() && relative_to != "world") {
      Warn(what + ": <pose relative_to=\"" + relative_to + "\"> read as a pose in the world");
    }
    return ToEigen(pose->Get<ignition::math::Pose3d>());
  }

  std::string file_;
  std::vector<std::string>* warnings_;
};

// ---- Models to obstacles --------------------------------------------------------------------

Eigen::Isometry3d ScaleTranslation(Eigen::Isometry3d T, const Eigen::Vector3d& scale) {
  T.translation() = scale.cwiseProduct(T.translation());
  return T;
}

// Where a mesh <uri> points: model://NAME/... in the model search path, file://PATH, or a plain
// path (relative ones against the SDF file that declared the mesh). InputError naming the URI and
// what was searched when no such file exists.
std::string ResolveMeshUri(const std::string& world_path, const std::string& uri,
                           const std::string& declared_in,
                           const std::vector<ModelSearchDirectory>& search) {
  namespace fs = std::filesystem;
  std::vector<std::string> candidates;
  if (uri.rfind(kModelScheme, 0) == 0) {
    const std::string rest = uri.substr(std::string(kModelScheme).size());
    for (const auto& d : search) {
      candidates.push_back(fs::absolute(fs::path(d.directory) / rest).lexically_normal().string());
    }
  } else if (uri.find("://") != std::string::npos && uri.rfind("file://", 0) != 0) {
    throw InputError(world_path + ": mesh <uri> " + uri +
                     ": expected model://, file:// or a file path (nothing is downloaded)");
  } else {
    fs::path file(uri.rfind("file://", 0) == 0 ? uri.substr(7) : uri);
    if (file.is_relative()) {
      const fs::path base = fs::path(declared_in.empty() ? world_path : declared_in).parent_path();
      file = base / file;
    }
    // Absolute, so that the message says which file was looked for, whatever the current folder.
    candidates.push_back(fs::absolute(file).lexically_normal().string());
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c)) return fs::path(c).lexically_normal().string();
  }
  std::string text = world_path + ": mesh <uri> " + uri + ": file not found; looked for ";
  if (candidates.empty()) text += "nothing (no model directory: none given, GAZEBO_MODEL_PATH and SDF_PATH unset)";
  for (size_t i = 0; i < candidates.size(); ++i) text += (i ? ", " : "") + candidates[i];
  throw InputError(text);
}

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
    const Eigen::Matrix3d R = T.rotation();
    const Eigen::Vector3d center = T.translation();
    const bool uniform_xy = std::abs(scale.x() - scale.y()) <= kScaleTolerance;
    const bool uniform = uniform_xy && std::abs(scale.y() - scale.z()) <= kScaleTolerance;
    if (type == sdf::GeometryType::BOX && geometry->BoxShape()) {
      const auto s = geometry->BoxShape()->Size();
      const Eigen::Vector3d size = scale.cwiseProduct(Eigen::Vector3d(s.X(), s.Y(), s.Z()));
      for (int k = 0; k < 3; ++k) {
        if (std::abs(std::abs(R(2, k)) - 1.0) > kAxisTolerance) continue;
        // Local axis k is vertical; axes i and j are horizontal.
        int i = (k + 1) % 3, j = (k + 2) % 3;
        BoxObstacle b;
        b.center = center;
        b.size = Eigen::Vector3d(size(i), size(j), size(k));
        b.yaw_rad = std::atan2(R(1, i), R(0, i));
        result_->world.obstacles.push_back(b);
        return;
      }
      BoxObstacle b;  // tilted: no local axis is vertical
      b.center = center;
      b.size = size;
      const Eigen::Vector3d rpy = RollPitchYawFromRotation(R);
      b.roll_rad = rpy.x();
      b.pitch_rad = rpy.y();
      b.yaw_rad = rpy.z();
      result_->world.obstacles.push_back(b);
      return;
    }
    if (type == sdf::GeometryType::CYLINDER && geometry->CylinderShape()) {
      if (!uniform_xy) {
        Note(where, "cylinder scaled by (" + FormatVector(scale) +
                        "), x != y: radius scaled by the larger");
      }
      CylinderObstacle c;
      c.center = center;
      c.radius = geometry->CylinderShape()->Radius() * std::max(scale.x(), scale.y());
      c.height = geometry->CylinderShape()->Length() * scale.z();
      if (std::abs(std::abs(R(2, 2)) - 1.0) > kAxisTolerance) {  // tilted out of the vertical
        const Eigen::Vector3d rpy = RollPitchYawFromRotation(R);
        c.roll_rad = rpy.x();
        c.pitch_rad = rpy.y();
        c.yaw_rad = rpy.z();
      }
      result_->world.obstacles.push_back(c);
      return;
    }
    if (type == sdf::GeometryType::SPHERE && geometry->SphereShape()) {
      if (!uniform) {
        Note(where, "sphere scaled non-uniformly (" + FormatVector(scale) +
                        "): radius scaled by the largest factor");
      }
      SphereObstacle s;
      s.center = center;
      s.radius = geometry->SphereShape()->Radius() * scale.maxCoeff();
      result_->world.obstacles.push_back(s);
      return;
    }
    if (type == sdf::GeometryType::PLANE && geometry->PlaneShape()) {
      const auto n = geometry->PlaneShape()->Normal();
      Eigen::Vector3d normal = R * Eigen::Vector3d(n.X(), n.Y(), n.Z()).normalized();
      if (std::abs(normal.z() - 1.0) < kAxisTolerance) return;  // the ground: skipped by design
      Warn(where, "non-horizontal plane");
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

std::string MissingModelMessage(const std::string& path, const std::string& uri,
                                const std::vector<ModelSearchDirectory>& search) {
  std::string name = uri.substr(std::string(kModelScheme).size());
  name = name.substr(0, name.find('/'));
  std::string text = path + ": <include> " + uri + ": model not found; searched ";
  if (search.empty()) {
    text += "no model directory (none given, GAZEBO_MODEL_PATH and SDF_PATH unset or empty)";
  }
  for (size_t i = 0; i < search.size(); ++i) {
    text += (i ? ", " : "") + search[i].directory + " [" + search[i].origin + "]";
    if (!std::filesystem::is_directory(search[i].directory)) text += " (not a directory)";
  }
  std::error_code ec;
  text += ", then the current directory " + std::filesystem::current_path(ec).string() +
          "; expected a directory " + name + "/ holding model.config in one of them (add its " +
          "parent with --model-path DIR, a sweep scene's \"model_path\" or GAZEBO_MODEL_PATH)";
  return text;
}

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

std::vector<ModelSearchDirectory> ModelSearchPath(const SdfImportOptions& options) {
  std::vector<ModelSearchDirectory> out;
  for (const auto& d : options.model_paths) {
    if (!d.empty()) out.push_back({d, "model path"});
  }
  for (const char* variable : {"GAZEBO_MODEL_PATH", "SDF_PATH"}) {
    for (const auto& d : SplitPathList(std::getenv(variable))) out.push_back({d, variable});
  }
  return out;
}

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
