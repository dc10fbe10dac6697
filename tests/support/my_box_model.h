#pragma once

// The Gazebo model the SDF import, sweep and CLI tests include as model://my_box: a static
// 1 x 1 x 2 m box whose collision sits 1 m above the model origin (so it stands on the ground).

#include <filesystem>
#include <fstream>
#include <string>

namespace warmstart::testing {

// Writes MODELS_DIR/my_box/{model.config, model.sdf}; returns `models_dir`.
inline std::string WriteMyBoxModel(const std::string& models_dir) {
  const std::filesystem::path dir = std::filesystem::path(models_dir) / "my_box";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "model.config") << R"(<?xml version="1.0"?>
<model>
  <name>my_box</name>
  <version>1.0</version>
  <sdf version="1.6">model.sdf</sdf>
</model>
)";
  std::ofstream(dir / "model.sdf") << R"(<?xml version="1.0"?>
<sdf version="1.6">
  <model name="my_box">
    <static>true</static>
    <link name="link">
      <collision name="collision">
        <pose>0 0 1 0 0 0</pose>
        <geometry><box><size>1 1 2</size></box></geometry>
      </collision>
    </link>
  </model>
</sdf>
)";
  return models_dir;
}

}  // namespace warmstart::testing
