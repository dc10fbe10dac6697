#pragma once

// The NEO network's architecture and data shapes (ModelConfig) and its input normalisation
// (InputNormalization), with their JSON form: what a model's metadata, `warmstart train --model`
// and the model card read and write. No libtorch here (learning/model.h is the network).

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "common/json_reader.h"
#include "learning/dataset.h"
#include "learning/network_input.h"

namespace warmstart::learning {

struct ModelConfig {
  // "small_resnet": a stem conv (stem_kernel, stem_stride; "patchify" 4 x 4 by default) to
  // encoder_channels[0], then one residual block (stride 2) per further entry, global average
  // pooling; sized for < 0.2 ms CPU inference at 64 x 48 (64x48 -> 16x12 -> 8x6 -> 4x3).
  // "resnet18": the paper's ResNet-18 topology (4 stages of 2 basic blocks, 64..512 channels,
  // batch norm), randomly initialised (no pretrained weights).
  std::string encoder = "small_resnet";
  std::vector<int> encoder_channels = {8, 16, 32};  // small_resnet only
  int stem_kernel = 4;                              // small_resnet only; odd: padded "same"
  int stem_stride = 4;
  bool batch_norm = false;  // small_resnet only (resnet18 always has it)
  int depth_features = 24;
  std::vector<int> inertial_layers = {48, 24, 24};  // the last is the inertial feature size
  std::vector<int> head_hidden = {48, 96, 96};
  double leaky_relu_slope = 0.01;
  int hypotheses = 1;  // k > 1: winner-takes-all training, k candidates at inference
  // Predict waypoints as offsets from the straight line start -> target (see the top). Off by
  // default: on the held-out problems of neural-solves.json it saved fewer iterations (15.4%)
  // than absolute waypoints (17.0%) with the same data and training.
  bool waypoint_residual = false;
  // What the data looks like (copied from the dataset meta when training).
  DepthInputConfig depth_input;
  int piece_count = 3;
  int dimension = 2;
  double min_piece_duration_s = 0.5;
  double max_piece_duration_s = 5.0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("encoder", &encoder, OneOf{{"small_resnet", "resnet18"}});
    a->Visit("encoder_channels", &encoder_channels, NonEmpty(), AtLeast{1});
    a->Visit("stem_kernel", &stem_kernel, InRange{1, 9});
    a->Visit("stem_stride", &stem_stride, InRange{1, 8});
    a->Visit("batch_norm", &batch_norm);
    a->Visit("depth_features", &depth_features, AtLeast{1});
    a->Visit("inertial_layers", &inertial_layers, NonEmpty(), AtLeast{1});
    a->Visit("head_hidden", &head_hidden, NonEmpty(), AtLeast{1});
    a->Visit("leaky_relu_slope", &leaky_relu_slope, NonNegative());
    a->Visit("hypotheses", &hypotheses, InRange{1, 64});
    a->Visit("waypoint_residual", &waypoint_residual);
    a->Visit("depth_input", &depth_input);
    a->Visit("piece_count", &piece_count, InRange{1, kMaxPieceCount});
    a->Visit("dimension", &dimension);
    a->Check(dimension == 2 || dimension == 3, "dimension", "2 or 3", dimension);
    a->Visit("min_piece_duration_s", &min_piece_duration_s, Positive());
    a->Visit("max_piece_duration_s", &max_piece_duration_s, Positive());
    a->Check(max_piece_duration_s > min_piece_duration_s, "max_piece_duration_s",
             "a number > min_piece_duration_s", max_piece_duration_s);
  }
  // Applies `reader`'s keys (the caller rejects unknown keys); every field as JSON.
  void Read(JsonObjectReader* reader) {
    JsonReadArchive archive(reader);
    Serialize(&archive);
  }
  nlohmann::json ToJson() const { return WriteJson(*this); }
  int waypoint_values() const { return dimension * (piece_count - 1); }
  int outputs_per_hypothesis() const { return waypoint_values() + piece_count; }
};

// Input normalisation, computed from the training set and stored with the weights.
struct InputNormalization {
  std::array<double, kInertialSize> inertial_mean{};
  std::array<double, kInertialSize> inertial_std{};  // a feature with std < 1e-6 gets 1
  double depth_scale_m = 6.0;                        // depth is divided by this (max range)

  static InputNormalization Identity(double depth_scale_m);
  static InputNormalization FromSamples(const std::vector<DatasetSample>& samples,
                                        const std::vector<size_t>& indices, double depth_scale_m);
  // Every key required (statistics have no defaults).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Require("inertial_mean");
    a->Visit("inertial_mean", &inertial_mean);
    a->Require("inertial_std");
    a->Visit("inertial_std", &inertial_std, Positive());
    a->Require("depth_scale_m");
    a->Visit("depth_scale_m", &depth_scale_m, Positive());
  }
  nlohmann::json ToJson() const { return WriteJson(*this); }
  void Read(JsonObjectReader* reader) {
    JsonReadArchive archive(reader);
    Serialize(&archive);
  }
};

}  // namespace warmstart::learning
