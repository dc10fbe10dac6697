#pragma once

// The paper's cost K (effort, time, obstacle and dynamics terms), its sampling options and its
// evaluation with gradients on a MINCO trajectory (CostEvaluator).

#include <Eigen/Core>

#include "common/map_view.h"
#include "optimizer/minco.h"

namespace warmstart::optimizer {

enum class PenaltyKind {
  kCubic,       // max(0, x)^3, the reference code's choice
  kSmoothedL1,  // 0 for x <= 0, (mu - x/2) (x/mu)^3 for x < mu, x - mu/2 beyond (GCOPTER-style)
};

// Where the obstacle and dynamics integrals are sampled.
enum class SampleRule {
  kTrapezoid,  // "trapezoid": samples_per_piece equal sub-intervals of each piece (times j T_i/K,
               // j = 0..K), trapezoid weights: smooth in T_i
  kFixedStep,  // "fixed_step": the reference's rule: N_i = int(T_i / sample_step_s) samples at
               // times j * sample_step_s, j = 0..N_i-1, weight sample_step_s (half at the first
               // and last); the tail of the piece is not sampled and N_i jumps with T_i
};
// Where the obstacle distance comes from.
enum class DistanceSource {
  kMap,            // "map": the map's own distance interpolant and its exact gradient
  kReferenceGrid,  // "reference_grid": the reference's ESDF (optimizer/reference_grid.h)
};
// The explicit time derivative of the sampled terms.
enum class TimeGradient {
  kExact,      // "exact": the derivative of the sampled cost as sampled (fixed_step: the
               // sample times do not move with T_i; the jumps of N_i are not differentiated)
  kReference,  // "reference": as the reference writes it: sample j of N_i adds
               // w (omega f / N_i + omega dt (j / N_i) df/dt), the trapezoid's formula with
               // dt in place of T_i / N_i; and the last piece's MINCO term evaluated at the
               // previous piece's duration (the reference's loop variable)
};

// The cost K = w_e effort + w_t time + w_o obstacle + w_d dynamics of the paper. Obstacle and
// dynamics terms are time integrals sampled by the trapezoid rule at `samples_per_piece` equal
// sub-intervals of each piece (times j T_i / K), so the sampled cost is smooth in T_i.
struct CostConfig {
  double weight_effort = 1.0;        // w_e, on the integral of squared jerk
  double weight_time = 1.0;          // w_t, on the total duration (s)
  double weight_obstacle = 10000.0;  // w_o
  double weight_dynamics = 1.0;      // w_d
  double safe_distance_m = 0.7;      // obstacle penalty starts below this clearance
  double max_speed_mps = 1.0;        // speed limit of the dynamics penalty
  double max_acceleration_mps2 = 0;  // acceleration limit; 0 disables it (reference: none)
  int samples_per_piece = 32;        // trapezoid sub-intervals per piece
  PenaltyKind penalty = PenaltyKind::kCubic;
  double smoothing = 0.01;           // mu of the smoothed-L1 penalty, in the penalty's units
  SampleRule sampling = SampleRule::kTrapezoid;
  double sample_step_s = 0.1;                   // fixed_step: time between samples
  DistanceSource distance = DistanceSource::kMap;
  double distance_grid_resolution_m = 0.1;      // reference_grid: cell size
  TimeGradient time_gradient = TimeGradient::kExact;
};

// Unweighted terms and the weighted total.
struct CostTerms {
  double effort = 0;    // integral of squared jerk, m^2/s^5
  double time_s = 0;    // total duration
  double obstacle = 0;  // time integral of the obstacle penalty
  double dynamics = 0;  // time integral of the speed (and acceleration) penalties
  double total = 0;
};

// Evaluates the cost of the trajectory held by `minco`, and when the gradient pointers are not
// null, its partial derivatives with respect to the coefficients (6M x D) and the explicit
// dependence on the durations (M). For D = 2 the trajectory lies in the plane z = altitude_m.
class CostEvaluator {
 public:
  CostEvaluator(const CostConfig& config, const MapView* map, double altitude_m)
      : config_(config), map_(map), altitude_m_(altitude_m) {}

  CostTerms Evaluate(const Minco& minco, Eigen::MatrixXd* grad_coefficients,
                     Eigen::VectorXd* grad_durations) const;

  const CostConfig& config() const { return config_; }

 private:
  template <int kDim>
  CostTerms EvaluateFixed(const Minco& minco, Eigen::MatrixXd* grad_coefficients,
                          Eigen::VectorXd* grad_durations) const;
  // Adds the sampled obstacle and dynamics terms to `terms`, and their gradients when the
  // gradient pointers are not null.
  template <int kDim>
  void AddSampledTerms(const Minco& minco, CostTerms* terms, Eigen::MatrixXd* grad_coefficients,
                       Eigen::VectorXd* grad_durations) const;
  CostConfig config_;
  const MapView* map_;
  double altitude_m_;
};

}  // namespace warmstart::optimizer
