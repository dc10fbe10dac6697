#pragma once

// What a network file promises about its inputs and outputs, for models the harness did not build
// itself: the `torchscript` section of a model card (docs/formats.md), which describes a
// TorchScript module written by Python's `torch.jit.save`. Also the encoding of an observation
// into the network's input tensors and the decoding of the raw outputs, shared by the `neural`
// initializer and the Python package (`warmstart.learning.encode`). No libtorch here.
//
// The module's signature: forward(depth: Tensor[B, 1, H, W] float32, inertial: Tensor[B, 24]
// float32) -> Tensor[B, k * (D (M-1) + M)] (any shape of B x that many values): per hypothesis
// the waypoints (planning body frame, metres, column-major: q1.x, q1.y[, q1.z], q2.x, ...) then
// the M durations. The inputs are exactly EncodeNetworkInputs' below: depth in metres and the raw
// inertial vector, unless the card carries `normalization`, which the harness then applies first.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/initial_guess.h"
#include "common/json_reader.h"
#include "learning/model_config.h"
#include "learning/network_input.h"
#include "planning/initializer.h"

namespace warmstart::learning {

// The inertial vector's layout (learning/network_input.h, InertialVector).
constexpr char kInertialLayout[] = "warmstart.inertial24/1";
constexpr char kTorchScriptFormat[] = "warmstart.torchscript/1";

struct TorchScriptInterface {
  // input
  DepthInputConfig depth_input;
  // Applied by the harness before the module ((x - mean) / std, depth / depth_scale_m); absent:
  // the module gets metres and the raw inertial vector (and normalises them itself, if at all).
  std::optional<InputNormalization> normalization;
  // output
  int piece_count = 3;  // M
  int dimension = 2;    // D
  int hypotheses = 1;   // k
  // true: the waypoint outputs are offsets the harness adds to the straight line
  // start + j/M (target - start) of the (raw) inertial input; false: absolute waypoints.
  bool waypoint_residual = false;
  // "time_map": each duration output is tau, T = (max - min) / (1 + e^-tau) + min (the model
  // file's and the optimizer's map); "seconds": the outputs are durations in seconds.
  std::string durations = "time_map";
  double min_piece_duration_s = 0.5;
  double max_piece_duration_s = 5.0;

  int waypoint_values() const { return dimension * (piece_count - 1); }
  int outputs_per_hypothesis() const { return waypoint_values() + piece_count; }
  int output_size() const { return hypotheses * outputs_per_hypothesis(); }

  // The card's "torchscript" object; every key is required except input.normalization
  // (null or absent: none), and unknown keys are rejected (errors name the card and key path).
  static TorchScriptInterface Read(JsonObjectReader* torchscript);
  nlohmann::json ToJson() const;
  // The interface of a built-in model exported as it is (NeoNet's forward: normalisation and
  // residual inside the module, taus out).
  static TorchScriptInterface OfModelConfig(const ModelConfig& config);
};

// The model card beside a model file: the same name with ".json" (`warmstart train` writes
// NAME.pt and NAME.json).
std::string ModelCardPath(const std::string& model_path);
// The card's "torchscript" section when the card exists and has one (the model is then a
// TorchScript module); nullopt when there is no card or it has none (a model file of
// `warmstart train`). A card that is not JSON, or a bad section, is an InputError naming it.
std::optional<TorchScriptInterface> ReadTorchScriptCard(const std::string& card_path);

// What the network is fed for one observation.
struct NetworkInputs {
  std::vector<float> depth;                  // height_px x width_px, row-major
  std::array<float, kInertialSize> inertial;  // as fed (normalised when asked)
  std::array<float, kInertialSize> raw_inertial;  // InertialVector(obs), for the residual
};
// DownsampleDepth and InertialVector, then `normalization` when given.
NetworkInputs EncodeNetworkInputs(const Observation& obs, const DepthInputConfig& depth_input,
                                  const std::optional<InputNormalization>& normalization);

// The k predictions of one raw output (interface.output_size() values), in the planning body
// frame: residual waypoints added, durations mapped.
std::vector<InitialGuess> DecodeNetworkOutputs(const std::vector<float>& raw,
                                               const TorchScriptInterface& interface,
                                               const std::array<float, kInertialSize>& raw_inertial);

}  // namespace warmstart::learning
