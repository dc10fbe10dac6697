#pragma once

// The sigmoid map between unconstrained solver variables and bounded piece durations.

#include <cmath>

namespace warmstart::optimizer {

// The paper's sigmoid map from an unconstrained variable tau to a piece duration in
// (min_s, max_s): T = (max_s - min_s) / (1 + e^-tau) + min_s.
struct TimeMap {
  double min_s = 0.5;
  double max_s = 5.0;

  double Duration(double tau) const { return (max_s - min_s) / (1.0 + std::exp(-tau)) + min_s; }
  // dT/dtau.
  double Derivative(double tau) const {
    const double sigma = 1.0 / (1.0 + std::exp(-tau));
    return (max_s - min_s) * sigma * (1.0 - sigma);
  }
  // Inverse of Duration for duration_s strictly inside (min_s, max_s).
  double Tau(double duration_s) const {
    return -std::log((max_s - min_s) / (duration_s - min_s) - 1.0);
  }
};

}  // namespace warmstart::optimizer
