#include "learning/fast_net.h"

#include <algorithm>
#include <cstring>

#include "common/target_clones.h"
#include "learning/network_input.h"

namespace warmstart::learning {
namespace {

template <typename M>
void LeakyRelu(float slope, M* m) {
  float* x = m->data();
  for (Eigen::Index i = 0; i < m->size(); ++i) x[i] = x[i] > 0 ? x[i] : slope * x[i];
}

// 16 floats, one output-channel block, as a GCC/Clang vector: arithmetic on it is lane by lane,
// lowered to whatever vector width the target has.
typedef float Floats16 __attribute__((vector_size(64)));

// Where the conv's geometry lives for the kernel below; the input is zero-padded already.
struct ConvShape {
  int in_channels, kernel, stride, padded_h, padded_w, ho, wo, padded_out;
};

// Output channels [o0, o0 + kChannelBlock) of every output pixel. Each output is bias + the sum
// over taps in (channel, ky, kx) order, the zero padding included, of weight * input, each
// product rounded and then added: this file is compiled with -ffp-contract=off (no fused
// multiply-add), so the instruction set that runs it changes the speed, never a bit of the
// result. kPixels output pixels at a time, so that many independent sums are in flight.
WARMSTART_TARGET_CLONES
void ConvChannelBlock(const ConvShape& s, const float* padded_input, const float* weight_by_tap,
                      int o0, float* out /* ho * wo x kChannelBlock */) {
  constexpr int kPixels = 8;
  static_assert(FastConv::kChannelBlock == 16, "Floats16 holds one block");
  const int k = s.kernel, pixels = s.ho * s.wo;
  for (int p0 = 0; p0 < pixels; p0 += kPixels) {
    int base[kPixels];
    for (int q = 0; q < kPixels; ++q) {
      const int p = p0 + q < pixels ? p0 + q : p0;  // past the end: recompute p0, unused
      base[q] = (p / s.wo) * s.stride * s.padded_w + (p % s.wo) * s.stride;
    }
    Floats16 acc[kPixels] = {};
    for (int c = 0; c < s.in_channels; ++c) {
      for (int ky = 0; ky < k; ++ky) {
        for (int kx = 0; kx < k; ++kx) {
          const int offset = (c * s.padded_h + ky) * s.padded_w + kx;
          Floats16 tap;
          std::memcpy(&tap,
                      weight_by_tap + static_cast<size_t>((c * k + ky) * k + kx) * s.padded_out + o0,
                      sizeof tap);
          for (int q = 0; q < kPixels; ++q) acc[q] += tap * padded_input[base[q] + offset];
        }
      }
    }
    for (int q = 0; q < kPixels && p0 + q < pixels; ++q) {
      std::memcpy(out + static_cast<size_t>(p0 + q) * FastConv::kChannelBlock, &acc[q],
                  sizeof acc[q]);
    }
  }
}

int PaddedChannels(int channels) {
  const int block = FastConv::kChannelBlock;
  return (channels + block - 1) / block * block;
}

}  // namespace

void FastConv::Prepare() {
  const int taps = in_channels * kernel * kernel, padded = PaddedChannels(out_channels);
  weight_by_tap.assign(static_cast<size_t>(taps) * padded, 0.0f);
  for (int o = 0; o < out_channels; ++o) {
    for (int t = 0; t < taps; ++t) weight_by_tap[static_cast<size_t>(t) * padded + o] = weight(o, t);
  }
}

RowMatrixXf FastConv::Forward(const RowMatrixXf& input, int* h, int* w) const {
  const int hp = *h + 2 * padding, wp = *w + 2 * padding;
  const ConvShape s{in_channels, kernel, stride, hp, wp, (hp - kernel) / stride + 1,
                    (wp - kernel) / stride + 1, PaddedChannels(out_channels)};
  thread_local std::vector<float> padded, block_out;
  const float* source = input.data();
  if (padding > 0) {
    padded.assign(static_cast<size_t>(in_channels) * hp * wp, 0.0f);
    for (int c = 0; c < in_channels; ++c) {
      for (int y = 0; y < *h; ++y) {
        std::copy_n(input.row(c).data() + y * *w, *w,
                    padded.data() + (static_cast<size_t>(c) * hp + y + padding) * wp + padding);
      }
    }
    source = padded.data();
  }
  const int pixels = s.ho * s.wo;
  block_out.resize(static_cast<size_t>(pixels) * kChannelBlock);
  RowMatrixXf output(out_channels, pixels);
  for (int o0 = 0; o0 < out_channels; o0 += kChannelBlock) {
    ConvChannelBlock(s, source, weight_by_tap.data(), o0, block_out.data());
    for (int j = 0; j < std::min(kChannelBlock, out_channels - o0); ++j) {
      float* row = output.row(o0 + j).data();
      for (int p = 0; p < pixels; ++p) {
        row[p] = block_out[static_cast<size_t>(p) * kChannelBlock + j] + bias(o0 + j);
      }
    }
  }
  *h = s.ho;
  *w = s.wo;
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
