#pragma once

// Private to the torch library (model.cc, trainer.cc): the libtorch modules behind NeoModel.
// Every file that includes this pays the ~20 s <torch/torch.h> compile; keep it to those two.

#include <torch/torch.h>

#include "learning/fast_net.h"
#include "learning/model.h"

namespace warmstart::learning {

// conv3x3 -> [bn] -> act -> conv3x3 -> [bn], plus a 1x1 projection when the shape changes.
class ResidualBlockImpl : public torch::nn::Module {
 public:
  ResidualBlockImpl(int in_channels, int out_channels, int stride, bool batch_norm, double slope);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Conv2d conv1_{nullptr}, conv2_{nullptr}, shortcut_{nullptr};
  torch::nn::BatchNorm2d bn1_{nullptr}, bn2_{nullptr}, shortcut_bn_{nullptr};
  double slope_;
};
TORCH_MODULE(ResidualBlock);

class NeoNetImpl : public torch::nn::Module {
 public:
  explicit NeoNetImpl(const ModelConfig& config);
  // depth: N x 1 x H x W in metres; inertial: N x 24 raw. Returns N x k x P raw outputs
  // (P = D (M-1) waypoints, then M taus).
  torch::Tensor forward(const torch::Tensor& depth_m, const torch::Tensor& inertial);
  // Splits raw outputs into waypoints (N x k x D(M-1)) and durations (N x k x M, seconds).
  std::pair<torch::Tensor, torch::Tensor> Decode(const torch::Tensor& raw) const;
  void SetNormalization(const InputNormalization& normalization);
  // The Eigen inference path with the same outputs (small_resnet only; null for resnet18).
  // Call after the weights or the normalisation change; the module must be in eval mode.
  std::unique_ptr<FastNet> BuildFastNet() const;

 private:
  ModelConfig config_;
  torch::nn::Sequential encoder_{nullptr};  // resnet18
  torch::nn::Conv2d stem_{nullptr};         // small_resnet
  torch::nn::BatchNorm2d stem_bn_{nullptr};
  std::vector<ResidualBlock> blocks_;
  torch::nn::Linear depth_fc_{nullptr};
  torch::nn::Sequential inertial_mlp_{nullptr};
  torch::nn::Sequential head_{nullptr};
  torch::Tensor inertial_mean_, inertial_std_, depth_scale_;  // buffers, saved with the weights
};
TORCH_MODULE(NeoNet);

struct NeoModel::Impl {
  ModelConfig config;
  InputNormalization normalization;
  NeoNet net{nullptr};
  std::unique_ptr<FastNet> fast;  // rebuilt by RebuildFast(); null: Predict uses torch
  void RebuildFast() {
    net->eval();
    fast = net->BuildFastNet();
  }
};

// The torch library's way into a model: the trainer trains its network in place.
struct NeoModelAccess {
  static NeoModel::Impl& Of(NeoModel& model) { return *model.impl_; }
};

// Stacks samples into tensors: depth N x 1 x H x W, inertial N x 24, waypoints N x D(M-1),
// durations N x M.
struct SampleTensors {
  torch::Tensor depth, inertial, waypoints, durations;
};
SampleTensors StackSamples(const std::vector<DatasetSample>& samples,
                           const std::vector<size_t>& indices, const ModelConfig& config);

}  // namespace warmstart::learning
