#include "sim/dryden_wind.h"

#include <algorithm>
#include <cmath>

#include "common/math_constants.h"
#include "common/random.h"

// Discretisation. A linear filter dx = A x dt + B dW has, over a step dt, the exact transition
// x_{k+1} = Phi x_k + e_k with Phi = exp(A dt) and e_k ~ N(0, Q), Q = P - Phi P Phi^T, where P is
// the stationary covariance of x. Scaling the states so that P does not depend on L / V keeps
// them stationary when the airspeed changes between steps, and the output gain then follows from
// requiring the output variance sigma^2 (which is what the PSD of the standard's H(s) driven by
// unit white noise integrates to).
//
// u, H = 1 / (1 + T s): one state of unit variance, Phi = exp(-dt / T), Q = 1 - Phi^2,
//   gust = sigma_u x. Its autocorrelation is exp(-t / T).
// v and w, H = (1 + sqrt(3) T s) / (1 + T s)^2: two equal first-order lags, z1 = n / (1 + T s),
//   z2 = z1 / (1 + T s). Since T s z2 = z1 - z2, the output is proportional to
//   sqrt(3) z1 + (1 - sqrt(3)) z2. With z1 of unit variance, P = [1 1/2; 1/2 1/2], under which
//   that combination has variance 2, so gust = sigma / sqrt(2) (sqrt(3) z1 + (1 - sqrt(3)) z2).
//   A = [-1 0; 1 -1] / T, so Phi = exp(-r) [1 0; r 1] with r = dt / T.

namespace warmstart::sim {
namespace {

constexpr double kMetresPerFoot = 0.3048;
constexpr double kMpsPerKnot = 1852.0 / 3600.0;
// The standard gives the low-altitude model for 10 ft <= h <= 1000 ft; a drone at 2 m (6.6 ft)
// gets the 10 ft values rather than ever shorter scale lengths (L_w = h tends to zero).
constexpr double kMinAltitudeFt = 10.0;
constexpr double kMaxAltitudeFt = 1000.0;

double WindAt20FtKnots(TurbulenceLevel level) {
  switch (level) {
    case TurbulenceLevel::kNone:
      return 0.0;
    case TurbulenceLevel::kLight:
      return 15.0;
    case TurbulenceLevel::kModerate:
      return 30.0;
    case TurbulenceLevel::kSevere:
      return 45.0;
  }
  return 0.0;
}

// Advances a unit-variance first-order Gauss-Markov state by r = dt / T.
void StepFirstOrder(double r, double* x, std::mt19937_64& rng) {
  const double phi = std::exp(-r);
  *x = phi * *x + std::sqrt(-std::expm1(-2.0 * r)) * StandardNormal(rng);
}

// Advances the two-lag cascade (stationary covariance [1 1/2; 1/2 1/2]) by r = dt / T.
void StepSecondOrder(double r, Eigen::Vector2d* z, std::mt19937_64& rng) {
  const double e2 = std::exp(-2.0 * r);
  const double one_minus_e2 = -std::expm1(-2.0 * r);  // accurate for small r
  // Q = P - Phi P Phi^T, element by element; q12 ~ r^2 and q22 ~ r^3 for small r.
  const double q11 = one_minus_e2;
  const double q12 = 0.5 * one_minus_e2 - r * e2;
  const double q22 = 0.5 * one_minus_e2 - (r * r + r) * e2;
  const double l11 = std::sqrt(q11);
  const double l21 = l11 > 0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
  const double n1 = StandardNormal(rng);
  const double n2 = StandardNormal(rng);
  const double phi = std::exp(-r);
  const Eigen::Vector2d z0 = *z;
  (*z)(0) = phi * z0(0) + l11 * n1;
  (*z)(1) = phi * (r * z0(0) + z0(1)) + l21 * n1 + l22 * n2;
}

double SecondOrderOutput(const Eigen::Vector2d& z) {
  const double sqrt3 = std::sqrt(3.0);
  return (sqrt3 * z(0) + (1.0 - sqrt3) * z(1)) / std::sqrt(2.0);
}

}  // namespace

const EnumNames<TurbulenceLevel>& TurbulenceLevelNames() {
  static const EnumNames<TurbulenceLevel> names = {{TurbulenceLevel::kNone, "none"},
                                                   {TurbulenceLevel::kLight, "light"},
                                                   {TurbulenceLevel::kModerate, "moderate"},
                                                   {TurbulenceLevel::kSevere, "severe"}};
  return names;
}

DrydenScales LowAltitudeDrydenScales(double altitude_m, TurbulenceLevel level) {
  const double h_ft = std::clamp(altitude_m / kMetresPerFoot, kMinAltitudeFt, kMaxAltitudeFt);
  const double d = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.sigma_w_mps = 0.1 * WindAt20FtKnots(level) * kMpsPerKnot;
  s.sigma_u_mps = s.sigma_w_mps / std::pow(d, 0.4);
  s.sigma_v_mps = s.sigma_u_mps;
  s.length_w_m = h_ft * kMetresPerFoot;
  s.length_u_m = h_ft / std::pow(d, 1.2) * kMetresPerFoot;
  s.length_v_m = s.length_u_m;
  return s;
}

Eigen::Vector3d MeanWindMps(const WindConfig& config) {
  if (!config.enabled) return Eigen::Vector3d::Zero();
  const double direction_rad = config.direction_deg * kPi / 180.0;
  return config.mean_speed_mps *
         Eigen::Vector3d(std::cos(direction_rad), std::sin(direction_rad), 0.0);
}

DrydenWind::DrydenWind(const WindConfig& config, uint64_t seed)
    : enabled_(config.enabled),
      turbulent_(config.enabled && config.turbulence != TurbulenceLevel::kNone),
      scales_(LowAltitudeDrydenScales(config.altitude_m, config.turbulence)),
      mean_mps_(MeanWindMps(config)),
      rng_(seed) {
  const double mean_speed = mean_mps_.norm();
  u_axis_ = mean_speed > 0 ? Eigen::Vector3d(mean_mps_ / mean_speed) : Eigen::Vector3d::UnitX();
  v_axis_ = Eigen::Vector3d(-u_axis_.y(), u_axis_.x(), 0.0);
  if (!turbulent_) return;
  // Draws from the stationary distributions: N(0, 1), and N(0, [1 1/2; 1/2 1/2]) through its
  // Cholesky factor [1 0; 1/2 1/2].
  u_state_ = StandardNormal(rng_);
  for (Eigen::Vector2d* z : {&v_state_, &w_state_}) {
    const double n1 = StandardNormal(rng_);
    const double n2 = StandardNormal(rng_);
    *z = Eigen::Vector2d(n1, 0.5 * n1 + 0.5 * n2);
  }
}

Eigen::Vector3d DrydenWind::Step(double dt_s, double airspeed_mps) {
  if (!enabled_) return Eigen::Vector3d::Zero();
  if (!turbulent_) return mean_mps_;
  const double v_mps = std::max(airspeed_mps, kMinAirspeedMps);
  StepFirstOrder(dt_s * v_mps / scales_.length_u_m, &u_state_, rng_);
  StepSecondOrder(dt_s * v_mps / scales_.length_v_m, &v_state_, rng_);
  StepSecondOrder(dt_s * v_mps / scales_.length_w_m, &w_state_, rng_);
  gust_mps_ = scales_.sigma_u_mps * u_state_ * u_axis_ +
              scales_.sigma_v_mps * SecondOrderOutput(v_state_) * v_axis_ +
              scales_.sigma_w_mps * SecondOrderOutput(w_state_) * Eigen::Vector3d::UnitZ();
  return mean_mps_ + gust_mps_;
}

}  // namespace warmstart::sim
