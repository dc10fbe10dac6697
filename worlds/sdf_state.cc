#include "worlds/sdf_state.h"

#include <ignition/math/Pose3.hh>
#include <ignition/math/Vector3.hh>

#include "common/error.h"
#include "worlds/sdf_geometry.h"

namespace warmstart::worlds {

WorldState StateReader::Read(const sdf::ElementPtr& world_element,
                             const std::string& world_name) {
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

ModelState StateReader::ReadModel(const sdf::ElementPtr& element, const std::string& name) {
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

std::optional<Eigen::Isometry3d> StateReader::Pose(const sdf::ElementPtr& element,
                                                   const std::string& what) {
  sdf::ElementPtr pose = element->FindElement("pose");
  if (!pose) return std::nullopt;
  const std::string relative_to = pose->Get<std::string>("relative_to");
  if (!relative_to.empty() && relative_to != "world") {
    Warn(what + ": <pose relative_to=\"" + relative_to + "\"> read as a pose in the world");
  }
  return ToEigen(pose->Get<ignition::math::Pose3d>());
}

}  // namespace warmstart::worlds
