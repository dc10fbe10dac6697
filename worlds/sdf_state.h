#pragma once

// The saved <state> block of an SDFormat world, read as Gazebo classic applies it at load: model
// and link poses in the world, model scales, nested models, deletions (for worlds/sdf_import.h).

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <sdf/Element.hh>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace warmstart::worlds {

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
  WorldState Read(const sdf::ElementPtr& world_element, const std::string& world_name);

 private:
  void Warn(const std::string& what) { warnings_->push_back("saved <state>: " + what); }

  ModelState ReadModel(const sdf::ElementPtr& element, const std::string& name);

  // The <pose> child of a state element: a pose in the world frame.
  std::optional<Eigen::Isometry3d> Pose(const sdf::ElementPtr& element, const std::string& what);

  std::string file_;
  std::vector<std::string>* warnings_;
};

}  // namespace warmstart::worlds
