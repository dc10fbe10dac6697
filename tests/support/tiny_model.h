#pragma once

// A tiny randomly initialised NEO model saved to a temp file, for tests that need a model file
// (the contract suite, the neural initializer). Links warmstart_learning_torch; no torch here.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "learning/model.h"

namespace warmstart::testing {

inline learning::ModelConfig TinyModelConfig() {
  learning::ModelConfig c;
  c.encoder_channels = {4, 8};
  c.inertial_layers = {16, 8};
  c.head_hidden = {16, 16};
  c.depth_features = 8;
  c.depth_input.width_px = 16;
  c.depth_input.height_px = 12;
  return c;
}

// Written once per process (seed 7) under the system temp directory, removed at exit.
inline std::string TinyModelPath() {
  struct TempModel {
    std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                ("warmstart-tiny-model-" + std::to_string(::getpid()));
    std::string path = (dir / "tiny.pt").string();
    TempModel() {
      std::filesystem::create_directories(dir);
      learning::NeoModel(TinyModelConfig(), 7).Save(path);
    }
    ~TempModel() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const TempModel model;
  return model.path;
}

}  // namespace warmstart::testing
