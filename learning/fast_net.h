#pragma once

// The inference path of the default NEO network in plain Eigen (no libtorch): libtorch's
// per-operator overhead and its batch-1 convolution path (generic BLAS in the Debian build) cost
// ~0.3-0.6 ms a forward pass here, this ~0.05 ms. NeoModel builds it from the trained torch
// module (batch norm, depth scale and inertial normalisation folded into the weights) and tests
// check it against the torch forward pass.

#include <Eigen/Core>
#include <vector>

namespace warmstart::learning {

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct FastConv {
  // Output channels are computed in blocks of this many (one vector register's worth).
  static constexpr int kChannelBlock = 16;

  int in_channels = 0, out_channels = 0, kernel = 1, stride = 1, padding = 0;
  RowMatrixXf weight;  // out x (in * kernel * kernel), torch's [out][in][ky][kx] order
  Eigen::VectorXf bias;
  // input: in x (h * w) channel-major; returns out x (ho * wo), updates h, w.
  RowMatrixXf Forward(const RowMatrixXf& input, int* h, int* w) const;
  // Fills weight_by_tap from weight; call once after setting weight.
  void Prepare();

  // (in * kernel * kernel) x out_channels rounded up to kChannelBlock, zero-padded: the weights
  // of one tap are contiguous over output channels.
  std::vector<float> weight_by_tap;
};

struct FastLinear {
  RowMatrixXf weight;  // out x in
  Eigen::VectorXf bias;
};

struct FastResidualBlock {
  FastConv conv1, conv2;
  bool has_shortcut = false;
  FastConv shortcut;
};

struct FastNet {
  int height = 0, width = 0;
  float slope = 0.01f;
  FastConv stem;
  std::vector<FastResidualBlock> blocks;
  FastLinear depth_fc;
  std::vector<FastLinear> inertial;  // each followed by LeakyReLU
  std::vector<FastLinear> head;      // each but the last followed by LeakyReLU
  // Residual waypoints (ModelConfig::waypoint_residual): D and M, 0 when off.
  int residual_dimension = 0, residual_pieces = 0, hypotheses = 1;

  // depth: height x width metres (row-major), inertial: 24 raw values. Returns the raw outputs
  // (k x (waypoints, taus)), as the torch module's forward. Thread-safe (no shared scratch).
  Eigen::VectorXf Forward(const float* depth, const float* inertial) const;
};

}  // namespace warmstart::learning
