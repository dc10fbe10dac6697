#include "sim/state_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace warmstart::sim {
namespace {

TEST(GaussMarkovEstimatorTest, ErrorsHaveTheirStationarySizeAndCorrelationTime) {
  const double sigma_p = 0.01, sigma_v = 0.02, tau = 1.0, dt = 0.01;
  GaussMarkovEstimator estimator(sigma_p, sigma_v, tau, 30, 0, 42);
  const int lag = static_cast<int>(tau / dt);
  std::vector<double> p;
  double sum_v2 = 0;
  const int steps = 400000;  // 4000 correlation times
  for (int i = 0; i < steps; ++i) {
    p.push_back(estimator.position_error_m().x());
    sum_v2 += estimator.velocity_error_mps().squaredNorm() / 3;
    estimator.Advance(dt);
  }
  double sum_p2 = 0, sum_lagged = 0;
  for (int i = 0; i < steps; ++i) sum_p2 += p[i] * p[i];
  for (int i = 0; i + lag < steps; ++i) sum_lagged += p[i] * p[i + lag];
  EXPECT_NEAR(std::sqrt(sum_p2 / steps) / sigma_p, 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(sum_v2 / steps) / sigma_v, 1.0, 0.1);
  EXPECT_NEAR(sum_lagged / (steps - lag) / (sum_p2 / steps), std::exp(-1.0), 0.1);
}

TEST(GaussMarkovEstimatorTest, NodeSeesSamplesAtThePublishRateAfterTheDelay) {
  const double dt = 0.002, delay = 0.05;
  GaussMarkovEstimator estimator(0, 0, 1, 30, delay, 1);  // no error: the estimate is the truth
  EstimateSample sample;
  for (int i = 0; i <= 500; ++i) {
    const double t = i * dt;
    const Eigen::Vector3d truth(t, 0, 0);  // moving at 1 m/s
    estimator.Publish(t, truth, Eigen::Vector3d(1, 0, 0));
    if (!estimator.NodeEstimate(t, &sample)) {
      EXPECT_LT(t, delay + 1e-9);
      continue;
    }
    // The latest sample published at a multiple of 1/30 s at least `delay` ago.
    const double newest_visible = std::floor((t - delay) * 30 + 1e-6) / 30;
    EXPECT_NEAR(sample.stamp_s, newest_visible, dt + 1e-9) << t;
    EXPECT_LE(sample.stamp_s, t - delay + 1e-9);
    EXPECT_DOUBLE_EQ(sample.position_m.x(), sample.stamp_s);
  }
}

TEST(GaussMarkovEstimatorTest, SameSeedSameErrorsOtherSeedOthers) {
  GaussMarkovEstimator a(0.01, 0.02, 1, 30, 0, 5), b(0.01, 0.02, 1, 30, 0, 5),
      c(0.01, 0.02, 1, 30, 0, 6);
  for (int i = 0; i < 100; ++i) {
    a.Advance(0.002);
    b.Advance(0.002);
    c.Advance(0.002);
  }
  EXPECT_EQ(a.position_error_m(), b.position_error_m());
  EXPECT_EQ(a.velocity_error_mps(), b.velocity_error_mps());
  EXPECT_NE(a.position_error_m(), c.position_error_m());
}

}  // namespace
}  // namespace warmstart::sim
