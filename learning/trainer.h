#pragma once

// Supervised training of the NEO network on expert data (no torch types here).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learning/dataset.h"
#include "learning/model_config.h"

namespace warmstart::learning {

struct TrainConfig {
  int epochs = 30;
  int batch_size = 64;
  double learning_rate = 1e-3;       // Adam
  double weight_decay = 0.0;         // Adam's L2 term
  bool mirror = false;               // add every training sample's mirror image (MirrorSample)
  std::string lr_schedule = "none";  // "none", "step" (x lr_gamma every lr_step_epochs), "cosine"
  int lr_step_epochs = 10;
  double lr_gamma = 0.5;
  uint64_t seed = 1;                  // initial weights, split and shuffling
  double val_fraction = 0.1;          // held out (seeded), >= 1 sample when the set has >= 2
  double duration_loss_weight = 1.0;  // loss = MSE(waypoints, m) + w MSE(durations, s)
  double wta_epsilon = 0.05;          // k > 1: (1 - eps) best hypothesis + eps mean of all
  int threads = 1;                    // libtorch intra-op threads; 1 is deterministic
  ModelConfig model;                  // its data fields are overwritten from the dataset meta

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("epochs", &epochs, AtLeast{1});
    a->Visit("batch_size", &batch_size, AtLeast{1});
    a->Visit("learning_rate", &learning_rate, Positive());
    a->Visit("weight_decay", &weight_decay, NonNegative());
    a->Visit("mirror", &mirror);
    a->Visit("lr_schedule", &lr_schedule, OneOf{{"none", "step", "cosine"}});
    a->Visit("lr_step_epochs", &lr_step_epochs, AtLeast{1});
    a->Visit("lr_gamma", &lr_gamma, Positive());
    a->Visit("seed", &seed);
    a->Visit("val_fraction", &val_fraction, NonNegative());
    a->Check(val_fraction < 1, "val_fraction", "a number in [0, 1)", val_fraction);
    a->Visit("duration_loss_weight", &duration_loss_weight, NonNegative());
    a->Visit("wta_epsilon", &wta_epsilon, NonNegative());
    a->Visit("threads", &threads, AtLeast{1});
    a->Visit("model", &model);
  }
  nlohmann::json ToJson() const { return WriteJson(*this); }
};

struct EpochStats {
  int epoch = 0;  // 1-based
  double train_loss = 0;
  double val_loss = 0;  // NaN without a validation set
  double learning_rate = 0;
  double time_s = 0;
  bool best = false;  // the checkpoint was written after this epoch
};

struct TrainResult {
  std::vector<EpochStats> epochs;
  int best_epoch = 0;
  double best_val_loss = 0;
  int64_t train_samples = 0, val_samples = 0;
  double train_samples_per_s = 0;  // forward + backward + step, averaged over the epochs
  nlohmann::json model;            // NeoModel::Describe() of the saved model
};

// The seeded split: (train indices, validation indices) of `count` samples.
std::pair<std::vector<size_t>, std::vector<size_t>> SplitIndices(size_t count, double val_fraction,
                                                                 uint64_t seed);

// Trains on `samples` (meta gives the shapes and time bounds), writing the best-on-validation
// model (the last one without a validation set) to `out_path` with NeoModel::Save. `progress`
// is called after every epoch. Deterministic for a seed with threads = 1.
// With `validation` (samples of other worlds: a per-world split), every sample of `samples`
// trains and `validation` alone decides the best epoch; `val_fraction` is then unused.
// Without it, a seeded per-sample split of `val_fraction` of `samples` validates.
TrainResult Train(const std::vector<DatasetSample>& samples, const DatasetMeta& meta,
                  const TrainConfig& config, const std::string& out_path,
                  const std::function<void(const EpochStats&)>& progress = {},
                  const std::vector<DatasetSample>* validation = nullptr);

// The model card written beside the weights (models/NAME.json).
// `validation_dir` / `validation_index_hash` are empty for a per-sample split.
nlohmann::json ModelCard(const TrainConfig& config, const TrainResult& result,
                         const std::string& command_line, const std::string& data_dir,
                         const std::string& data_index_hash, const std::string& validation_dir = "",
                         const std::string& validation_index_hash = "");

}  // namespace warmstart::learning
