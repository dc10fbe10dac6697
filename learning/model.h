#pragma once

// The NEO network (no torch types here; the libtorch module lives behind a pimpl in model.cc;
// its architecture and input normalisation are learning/model_config.h).
//
//   depth (1 x H x W, metres / depth_scale_m) -> encoder -> Linear -> 24 visual features
//   inertial 24-vector, (x - mean) / std    -> MLP [48, 24, 24] -> 24 inertial features
//   concat (48) -> MLP hidden [48, 96, 96] -> Linear -> k x (D (M-1) waypoints + M taus)
//   waypoints: body frame of the planning start, metres; with waypoint_residual the network's
//              outputs are offsets added to the straight-line waypoints start + j/M (target -
//              start), j = 1..M-1 (the uniform guess), taken from the inertial input
//   durations: T = (max_s - min_s) / (1 + e^-tau) + min_s (the optimizer's time map), so every
//              prediction is inside the bounds.
// LeakyReLU after every hidden layer.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/initial_guess.h"
#include "learning/dataset.h"
#include "learning/model_config.h"
#include "learning/network_input.h"

namespace warmstart::learning {

// One prediction in the planning body frame: waypoints D x (M-1), durations M.
using BodyPrediction = InitialGuess;

class NeoModel {
 public:
  // A randomly initialised model (torch::manual_seed(seed) first).
  NeoModel(const ModelConfig& config, uint64_t seed);
  ~NeoModel();
  NeoModel(NeoModel&&) noexcept;
  NeoModel& operator=(NeoModel&&) noexcept;

  // Loads a file written by Save (weights, config and normalisation in one archive). A missing,
  // truncated or foreign file is an InputError naming the file.
  static NeoModel Load(const std::string& path);
  void Save(const std::string& path) const;

  // The k hypotheses for one input, in the planning body frame, durations inside the model's
  // time bounds. `depth_m` is the downsampled image (DownsampleDepth). small_resnet runs on
  // the Eigen path (fast_net.h), resnet18 on libtorch under torch::InferenceMode; both are
  // thread-safe (read-only).
  std::vector<BodyPrediction> Predict(const std::vector<float>& depth_m,
                                      const InertialVector24& inertial) const;
  // The raw network output (k * outputs_per_hypothesis values: waypoints then taus per
  // hypothesis) for a batch, for tests that compare models bit for bit.
  std::vector<float> RawOutputs(const std::vector<DatasetSample>& samples) const;

  const ModelConfig& config() const;
  const InputNormalization& normalization() const;
  void set_normalization(const InputNormalization& normalization);
  int64_t parameter_count() const;
  // The architecture, normalisation and parameter count as JSON (for the model card).
  nlohmann::json Describe() const;

 private:
  struct Impl;                   // the libtorch modules (learning/model_impl.h)
  friend struct NeoModelAccess;  // the trainer's way to them (learning/model_impl.h)
  explicit NeoModel(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The one place that sets libtorch's intra-op thread count, which is process-wide: the trainer
// (TrainConfig::threads) and the `neural` initializers (NeuralConfig::threads, used by the
// libtorch path of models with a pretrained encoder; the Eigen path is single-threaded) call
// it. The first call sets the count; a later call with the same count does nothing, and one with
// another count throws InputError instead of changing it under every other user in the process.
void ConfigureTorchThreads(int threads);

}  // namespace warmstart::learning
