#include "learning/fast_net.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace warmstart::learning {
namespace {

// The conv by its definition: bias + the sum over taps in (channel, ky, kx) order, the zero
// padding included, each product rounded and then added. This file is compiled without
// fused multiply-add, as fast_net.cc is.
RowMatrixXf ReferenceConv(const FastConv& conv, const RowMatrixXf& input, int h, int w) {
  const int k = conv.kernel;
  const int ho = (h + 2 * conv.padding - k) / conv.stride + 1;
  const int wo = (w + 2 * conv.padding - k) / conv.stride + 1;
  RowMatrixXf out(conv.out_channels, ho * wo);
  for (int o = 0; o < conv.out_channels; ++o) {
    for (int oy = 0; oy < ho; ++oy) {
      for (int ox = 0; ox < wo; ++ox) {
        float acc = 0.0f;
        for (int c = 0; c < conv.in_channels; ++c) {
          for (int ky = 0; ky < k; ++ky) {
            for (int kx = 0; kx < k; ++kx) {
              const int iy = oy * conv.stride - conv.padding + ky;
              const int ix = ox * conv.stride - conv.padding + kx;
              const bool inside = iy >= 0 && iy < h && ix >= 0 && ix < w;
              const float x = inside ? input(c, iy * w + ix) : 0.0f;
              const float product = conv.weight(o, (c * k + ky) * k + kx) * x;
              acc += product;
            }
          }
        }
        out(o, oy * wo + ox) = acc + conv.bias(o);
      }
    }
  }
  return out;
}

FastConv RandomConv(int in, int out, int kernel, int stride, std::mt19937* rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  FastConv conv;
  conv.in_channels = in;
  conv.out_channels = out;
  conv.kernel = kernel;
  conv.stride = stride;
  conv.padding = kernel % 2 == 1 ? kernel / 2 : 0;
  conv.weight = RowMatrixXf::NullaryExpr(out, in * kernel * kernel, [&] { return n(*rng); });
  conv.bias = Eigen::VectorXf::NullaryExpr(out, [&] { return n(*rng); });
  conv.Prepare();
  return conv;
}

// Whatever instruction set the kernel runs on, each output is the same float as the definition
// gives: no reordered sums, no fused multiply-add. Shapes of the default network plus ones
// whose channel count is not a multiple of the kernel's block.
TEST(FastConvTest, EqualsTheDefinitionBitForBit) {
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.0f, 1.0f);
  struct Case {
    int in, out, kernel, stride, h, w;
  };
  for (const Case& c : {Case{1, 8, 4, 4, 48, 64}, Case{8, 16, 3, 2, 12, 16},
                        Case{16, 16, 3, 1, 6, 8}, Case{8, 16, 1, 2, 12, 16},
                        Case{16, 32, 3, 2, 6, 8}, Case{32, 32, 3, 1, 3, 4},
                        Case{5, 21, 3, 1, 7, 9}, Case{3, 40, 5, 2, 11, 10}}) {
    const FastConv conv = RandomConv(c.in, c.out, c.kernel, c.stride, &rng);
    const RowMatrixXf input = RowMatrixXf::NullaryExpr(c.in, c.h * c.w, [&] { return n(rng); });
    int h = c.h, w = c.w;
    const RowMatrixXf got = conv.Forward(input, &h, &w);
    const RowMatrixXf expected = ReferenceConv(conv, input, c.h, c.w);
    ASSERT_EQ(got.rows(), expected.rows());
    ASSERT_EQ(got.cols(), expected.cols());
    EXPECT_EQ(std::memcmp(got.data(), expected.data(), sizeof(float) * got.size()), 0)
        << c.in << " -> " << c.out << ", kernel " << c.kernel << ", stride " << c.stride;
  }
}

}  // namespace
}  // namespace warmstart::learning
