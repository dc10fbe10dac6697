#include "learning/fast_net.h"

#include "learning/dataset.h"

namespace warmstart::learning {
namespace {

template <typename M>
void LeakyRelu(float slope, M* m) {
  float* x = m->data();
  for (Eigen::Index i = 0; i < m->size(); ++i) x[i] = x[i] > 0 ? x[i] : slope * x[i];
}

}  // namespace

RowMatrixXf FastConv::Forward(const RowMatrixXf& input, int* h, int* w) const {
  const int ho = (*h + 2 * padding - kernel) / stride + 1;
  const int wo = (*w + 2 * padding - kernel) / stride + 1;
  // im2col: one row per (channel, ky, kx), one column per output pixel.
  RowMatrixXf columns(in_channels * kernel * kernel, ho * wo);
  for (int c = 0; c < in_channels; ++c) {
    const float* image = input.row(c).data();
    for (int ky = 0; ky < kernel; ++ky) {
      for (int kx = 0; kx < kernel; ++kx) {
        float* out = columns.row((c * kernel + ky) * kernel + kx).data();
        for (int oy = 0; oy < ho; ++oy) {
          const int iy = oy * stride - padding + ky;
          if (iy < 0 || iy >= *h) {
            for (int ox = 0; ox < wo; ++ox) out[oy * wo + ox] = 0.0f;
            continue;
          }
          for (int ox = 0; ox < wo; ++ox) {
            const int ix = ox * stride - padding + kx;
            out[oy * wo + ox] = (ix >= 0 && ix < *w) ? image[iy * *w + ix] : 0.0f;
          }
        }
      }
    }
  }
  RowMatrixXf output = weight * columns;
  output.colwise() += bias;
  *h = ho;
  *w = wo;
  return output;
}

Eigen::VectorXf FastNet::Forward(const float* depth, const float* inertial_in) const {
  RowMatrixXf x = Eigen::Map<const RowMatrixXf>(depth, 1, height * width);
  int h = height, w = width;
  x = stem.Forward(x, &h, &w);
  LeakyRelu(slope, &x);
  for (const auto& block : blocks) {
    int h1 = h, w1 = w;
    RowMatrixXf y = block.conv1.Forward(x, &h1, &w1);
    LeakyRelu(slope, &y);
    int h2 = h1, w2 = w1;
    y = block.conv2.Forward(y, &h2, &w2);
    if (block.has_shortcut) {
      int hs = h, ws = w;
      y += block.shortcut.Forward(x, &hs, &ws);
    } else {
      y += x;
    }
    LeakyRelu(slope, &y);
    x = std::move(y);
    h = h2;
    w = w2;
  }
  Eigen::VectorXf visual = depth_fc.weight * x.rowwise().mean() + depth_fc.bias;
  LeakyRelu(slope, &visual);

  Eigen::VectorXf v = Eigen::Map<const Eigen::VectorXf>(inertial_in, 24);
  for (const auto& layer : inertial) {
    v = layer.weight * v + layer.bias;
    LeakyRelu(slope, &v);
  }
  Eigen::VectorXf features(visual.size() + v.size());
  features << visual, v;
  for (size_t i = 0; i < head.size(); ++i) {
    features = head[i].weight * features + head[i].bias;
    if (i + 1 < head.size()) LeakyRelu(slope, &features);
  }
  if (residual_pieces > 0) {
    const int d = residual_dimension, m = residual_pieces;
    const int per_hypothesis = static_cast<int>(features.size()) / hypotheses;
    for (int k = 0; k < hypotheses; ++k) {
      for (int j = 1; j < m; ++j) {
        for (int a = 0; a < d; ++a) {
          const float start = inertial_in[kInertialStartPosition + a];
          const float target = inertial_in[kInertialTargetPosition + a];
          features(k * per_hypothesis + (j - 1) * d + a) +=
              start + (target - start) * (static_cast<float>(j) / static_cast<float>(m));
        }
      }
    }
  }
  return features;
}

}  // namespace warmstart::learning
