// learning/model_config.h: the normalisation statistics. In warmstart_learning, so readers and
// tools need not link torch.

#include <climits>
#include <cmath>

#include "common/error.h"
#include "learning/model_config.h"

namespace warmstart::learning {
InputNormalization InputNormalization::Identity(double depth_scale_m) {
  InputNormalization n;
  n.inertial_mean.fill(0.0);
  n.inertial_std.fill(1.0);
  n.depth_scale_m = depth_scale_m;
  return n;
}

InputNormalization InputNormalization::FromSamples(const std::vector<DatasetSample>& samples,
                                                   const std::vector<size_t>& indices,
                                                   double depth_scale_m) {
  InputNormalization n = Identity(depth_scale_m);
  if (indices.empty()) return n;
  for (int f = 0; f < kInertialSize; ++f) {
    double sum = 0, sum_sq = 0;
    for (size_t i : indices) sum += samples[i].inertial[f];
    const double mean = sum / indices.size();
    for (size_t i : indices) sum_sq += std::pow(samples[i].inertial[f] - mean, 2);
    const double std = std::sqrt(sum_sq / indices.size());
    n.inertial_mean[f] = mean;
    n.inertial_std[f] = std < 1e-6 ? 1.0 : std;
  }
  return n;
}

}  // namespace warmstart::learning
