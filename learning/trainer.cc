#include "learning/trainer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "common/error.h"
#include "common/math_constants.h"
#include "learning/model_impl.h"

namespace warmstart::learning {
namespace {

// Fisher-Yates with our own index draw, so the order does not depend on the standard library.
void Shuffle(std::vector<size_t>* v, std::mt19937_64* rng) {
  for (size_t i = v->size(); i > 1; --i) {
    const size_t j = static_cast<size_t>((*rng)() % i);
    std::swap((*v)[i - 1], (*v)[j]);
  }
}

double LearningRate(const TrainConfig& c, int epoch /* 0-based */) {
  if (c.lr_schedule == "step") {
    return c.learning_rate * std::pow(c.lr_gamma, epoch / std::max(1, c.lr_step_epochs));
  }
  if (c.lr_schedule == "cosine" && c.epochs > 1) {
    return c.learning_rate * 0.5 * (1.0 + std::cos(kPi * epoch / c.epochs));
  }
  return c.learning_rate;
}

// Per-sample loss (N), winner-takes-all over the hypotheses.
torch::Tensor SampleLoss(NeoNetImpl& net, const torch::Tensor& depth, const torch::Tensor& inertial,
                         const torch::Tensor& waypoints, const torch::Tensor& durations,
                         const TrainConfig& c) {
  auto [wp, du] = net.Decode(net.forward(depth, inertial));
  const torch::Tensor wp_err = (wp - waypoints.unsqueeze(1)).pow(2).mean(2);
  const torch::Tensor du_err = (du - durations.unsqueeze(1)).pow(2).mean(2);
  const torch::Tensor per_hypothesis = wp_err + c.duration_loss_weight * du_err;  // N x k
  if (per_hypothesis.size(1) == 1) return per_hypothesis.squeeze(1);
  const torch::Tensor best = std::get<0>(per_hypothesis.min(1));
  return (1.0 - c.wta_epsilon) * best + c.wta_epsilon * per_hypothesis.mean(1);
}

torch::Tensor Rows(const torch::Tensor& t, const torch::Tensor& index) {
  return t.index_select(0, index);
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

std::pair<std::vector<size_t>, std::vector<size_t>> SplitIndices(size_t count, double val_fraction,
                                                                 uint64_t seed) {
  std::vector<size_t> all(count);
  for (size_t i = 0; i < count; ++i) all[i] = i;
  std::mt19937_64 rng(seed ^ 0x5eed5eed5eed5eedull);
  Shuffle(&all, &rng);
  size_t val = static_cast<size_t>(std::llround(val_fraction * static_cast<double>(count)));
  if (val_fraction > 0 && count >= 2) val = std::max<size_t>(val, 1);
  if (count > 0) val = std::min(val, count - 1);
  std::vector<size_t> validation(all.begin(), all.begin() + val);
  std::vector<size_t> train(all.begin() + val, all.end());
  std::sort(validation.begin(), validation.end());
  std::sort(train.begin(), train.end());
  return {train, validation};
}

namespace {

void CheckTrainConfig(const TrainConfig& config) {
  if (config.epochs < 1 || config.batch_size < 1 || !(config.learning_rate > 0) ||
      !(config.val_fraction >= 0 && config.val_fraction < 1)) {
    throw InputError(
        "train: expected epochs >= 1, batch >= 1, lr > 0 and val fraction in "
        "[0, 1)");
  }
  if (config.lr_schedule != "none" && config.lr_schedule != "step" &&
      config.lr_schedule != "cosine") {
    throw InputError("train: lr schedule: expected none, step or cosine, got \"" +
                     config.lr_schedule + "\"");
  }
}

// The architecture of `config` with the data fields of the dataset.
ModelConfig ModelConfigFor(const TrainConfig& config, const DatasetMeta& meta) {
  ModelConfig model_config = config.model;
  model_config.depth_input = meta.depth;
  model_config.piece_count = meta.piece_count;
  model_config.dimension = meta.dimension;
  model_config.min_piece_duration_s = meta.min_piece_duration_s;
  model_config.max_piece_duration_s = meta.max_piece_duration_s;
  return model_config;
}

// What an epoch trains on and validates on, by index into `*train_samples` and `*val_samples`.
struct TrainingSets {
  std::vector<DatasetSample> mirrored;  // with `mirror`: the split's samples, then their mirrors
  const std::vector<DatasetSample>* train_samples = nullptr;
  const std::vector<DatasetSample>* val_samples = nullptr;
  std::vector<size_t> train_idx, val_idx;
};

// The training set is the split's samples, and with `mirror` their mirror images after them;
// validation stays unmirrored. Filled in place: `train_samples` may point into `sets` itself.
void MakeTrainingSets(const std::vector<DatasetSample>& samples, const DatasetMeta& meta,
                      const TrainConfig& config, const std::vector<DatasetSample>* validation,
                      TrainingSets* sets) {
  std::vector<size_t> split_train_idx;
  if (validation != nullptr) {
    if (validation->empty()) throw InputError("train: the validation dataset has no samples");
    split_train_idx.resize(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) split_train_idx[i] = i;
    sets->val_idx.resize(validation->size());
    for (size_t i = 0; i < validation->size(); ++i) sets->val_idx[i] = i;
  } else {
    std::tie(split_train_idx, sets->val_idx) =
        SplitIndices(samples.size(), config.val_fraction, config.seed);
  }
  sets->val_samples = validation != nullptr ? validation : &samples;
  sets->train_idx = split_train_idx;
  sets->train_samples = &samples;
  if (config.mirror) {
    sets->mirrored.reserve(2 * split_train_idx.size());
    for (size_t i : split_train_idx) sets->mirrored.push_back(samples[i]);
    for (size_t i : split_train_idx) {
      sets->mirrored.push_back(
          MirrorSample(samples[i], meta.depth.width_px, meta.depth.height_px, meta.dimension));
    }
    sets->train_idx.resize(sets->mirrored.size());
    for (size_t i = 0; i < sets->train_idx.size(); ++i) sets->train_idx[i] = i;
    sets->train_samples = &sets->mirrored;
  }
}

// One pass over `train` in `order`, a batch a step; the summed loss (per-sample mean x rows).
double TrainOneEpoch(NeoNetImpl& net, torch::optim::Adam& optimizer, const SampleTensors& train,
                     const std::vector<size_t>& order, const TrainConfig& config) {
  net.train();
  double loss_sum = 0;
  for (size_t begin = 0; begin < order.size(); begin += config.batch_size) {
    const size_t end = std::min(order.size(), begin + config.batch_size);
    std::vector<int64_t> rows(order.begin() + begin, order.begin() + end);
    const torch::Tensor index = torch::tensor(rows, torch::kLong);
    optimizer.zero_grad();
    const torch::Tensor loss =
        SampleLoss(net, Rows(train.depth, index), Rows(train.inertial, index),
                   Rows(train.waypoints, index), Rows(train.durations, index), config)
            .mean();
    loss.backward();
    optimizer.step();
    loss_sum += loss.item<double>() * static_cast<double>(end - begin);
  }
  return loss_sum;
}

// The mean loss over the validation tensors, in chunks of 512 samples.
double ValidationLoss(NeoNetImpl& net, const SampleTensors& val, const TrainConfig& config) {
  torch::NoGradGuard no_grad;
  double sum = 0;
  const int64_t n = val.depth.size(0);
  for (int64_t begin = 0; begin < n; begin += 512) {
    const int64_t len = std::min<int64_t>(512, n - begin);
    sum += SampleLoss(net, val.depth.narrow(0, begin, len), val.inertial.narrow(0, begin, len),
                      val.waypoints.narrow(0, begin, len), val.durations.narrow(0, begin, len),
                      config)
               .sum()
               .item<double>();
  }
  return sum / static_cast<double>(n);
}

// Sets the learning rate of every parameter group.
void SetLearningRate(double lr, torch::optim::Adam* optimizer) {
  for (auto& group : optimizer->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
}

// After an epoch: its validation loss (NaN without validation), whether it is the best so far
// (without validation, always: the last is kept), and then the checkpoint to `out_path`.
void ValidateAndCheckpoint(const NeoModel& model, NeoNetImpl& net, const SampleTensors& val,
                           bool has_validation, const TrainConfig& config,
                           const std::string& out_path, EpochStats* epoch, TrainResult* result) {
  EpochStats& stats = *epoch;
  stats.val_loss = std::numeric_limits<double>::quiet_NaN();
  net.eval();
  if (has_validation) {
    stats.val_loss = ValidationLoss(net, val, config);
    stats.best = stats.val_loss < result->best_val_loss;
  } else {
    stats.best = true;  // no validation: keep the last
  }
  if (stats.best) {
    result->best_epoch = stats.epoch;
    if (has_validation) result->best_val_loss = stats.val_loss;
    model.Save(out_path);
  }
}

}  // namespace

TrainResult Train(const std::vector<DatasetSample>& samples, const DatasetMeta& meta,
                  const TrainConfig& config, const std::string& out_path,
                  const std::function<void(const EpochStats&)>& progress,
                  const std::vector<DatasetSample>* validation) {
  if (samples.empty()) throw InputError("train: the dataset has no samples");
  CheckTrainConfig(config);
  ConfigureTorchThreads(config.threads);
  const ModelConfig model_config = ModelConfigFor(config, meta);
  TrainingSets sets;
  MakeTrainingSets(samples, meta, config, validation, &sets);
  const std::vector<size_t>& train_idx = sets.train_idx;
  const std::vector<size_t>& val_idx = sets.val_idx;

  NeoModel model(model_config, config.seed);
  model.set_normalization(
      InputNormalization::FromSamples(*sets.train_samples, train_idx, meta.depth.max_range_m));
  NeoNetImpl& net = *NeoModelAccess::Of(model).net;

  const SampleTensors train = StackSamples(*sets.train_samples, train_idx, model_config);
  const SampleTensors val = StackSamples(*sets.val_samples, val_idx, model_config);
  torch::optim::Adam optimizer(
      net.parameters(),
      torch::optim::AdamOptions(config.learning_rate).weight_decay(config.weight_decay));

  TrainResult result;
  result.train_samples = static_cast<int64_t>(train_idx.size());
  result.val_samples = static_cast<int64_t>(val_idx.size());
  result.best_val_loss = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(config.seed ^ 0x0123456789abcdefull);
  std::vector<size_t> order(train_idx.size());
  double train_time_s = 0;
  int64_t trained = 0;

  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    const double lr = LearningRate(config, epoch);
    SetLearningRate(lr, &optimizer);
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    Shuffle(&order, &rng);
    const double loss_sum = TrainOneEpoch(net, optimizer, train, order, config);
    train_time_s += Seconds(epoch_start);
    trained += static_cast<int64_t>(order.size());

    EpochStats stats;
    stats.epoch = epoch + 1;
    stats.learning_rate = lr;
    stats.train_loss = loss_sum / static_cast<double>(order.size());
    ValidateAndCheckpoint(model, net, val, !val_idx.empty(), config, out_path, &stats, &result);
    stats.time_s = Seconds(epoch_start);
    result.epochs.push_back(stats);
    if (progress) progress(stats);
  }
  if (val_idx.empty()) result.best_val_loss = std::numeric_limits<double>::quiet_NaN();
  result.train_samples_per_s = train_time_s > 0 ? trained / train_time_s : 0;
  NeoModelAccess::Of(model).RebuildFast();
  result.model = model.Describe();
  return result;
}

}  // namespace warmstart::learning
