#include "optimizer/cost.h"

#include "common/trajectory.h"

namespace warmstart::optimizer {

double CostEvaluator::Penalty(double x, double* derivative) const {
  if (x <= 0) {
    *derivative = 0;
    return 0;
  }
  if (config_.penalty == PenaltyKind::kCubic) {
    *derivative = 3 * x * x;
    return x * x * x;
  }
  const double mu = config_.smoothing;
  if (x < mu) {
    const double r = x / mu;
    *derivative = r * r * (3 * mu - 2 * x) / mu;  // d/dx of (mu - x/2) r^3
    return (mu - 0.5 * x) * r * r * r;
  }
  *derivative = 1;
  return x - 0.5 * mu;
}

CostTerms CostEvaluator::Evaluate(const Minco& minco, Eigen::MatrixXd* grad_coefficients,
                                  Eigen::VectorXd* grad_durations) const {
  return minco.dimension() == 2 ? EvaluateFixed<2>(minco, grad_coefficients, grad_durations)
                                : EvaluateFixed<3>(minco, grad_coefficients, grad_durations);
}

namespace {

// Adds the gradients of the weighted effort and total-time terms. The energy gradient goes
// through per-thread buffers, so that an evaluation allocates nothing once they have grown.
void AddEffortAndTimeGradient(const Minco& minco, const CostConfig& config, int dim,
                              Eigen::MatrixXd* grad_coefficients, Eigen::VectorXd* grad_durations) {
  const int m = minco.piece_count();
  thread_local Eigen::MatrixXd effort_grad_c;
  thread_local Eigen::VectorXd effort_grad_t;
  effort_grad_c.setZero(6 * m, dim);
  effort_grad_t.setZero(m);
  minco.AddEnergyGradient(&effort_grad_c, &effort_grad_t);
  *grad_coefficients += config.weight_effort * effort_grad_c;
  *grad_durations += config.weight_effort * effort_grad_t;
  grad_durations->array() += config.weight_time;
}

// The monomial bases of orders 0, 1 and 2 at t, as MonomialBasis computes them (the same
// products in the same order, so the same values), sharing the powers of t.
void MonomialBases012(double t, Eigen::Matrix<double, 6, 1>* b0,
                             Eigen::Matrix<double, 6, 1>* b1, Eigen::Matrix<double, 6, 1>* b2) {
  double power[6];
  power[0] = 1;
  for (int n = 1; n < 6; ++n) power[n] = power[n - 1] * t;
  for (int k = 0; k < 6; ++k) {
    (*b0)(k) = power[k];
    (*b1)(k) = k >= 1 ? static_cast<double>(k) * power[k - 1] : 0.0;
    (*b2)(k) = k >= 2 ? static_cast<double>(k * (k - 1)) * power[k - 2] : 0.0;
  }
}

}  // namespace

template <int kDim>
CostTerms CostEvaluator::EvaluateFixed(const Minco& minco, Eigen::MatrixXd* grad_coefficients,
                                       Eigen::VectorXd* grad_durations) const {
  const int m = minco.piece_count();
  const int dim = kDim;
  const bool want_gradient = grad_coefficients != nullptr;
  if (want_gradient) {
    grad_coefficients->setZero(6 * m, dim);
    grad_durations->setZero(m);
  }
  CostTerms terms;
  terms.effort = minco.Energy();
  terms.time_s = minco.durations_s().sum();
  AddSampledTerms<kDim>(minco, &terms, grad_coefficients, grad_durations);
  terms.total = config_.weight_effort * terms.effort + config_.weight_time * terms.time_s +
                config_.weight_obstacle * terms.obstacle + config_.weight_dynamics * terms.dynamics;
  if (want_gradient) {
    AddEffortAndTimeGradient(minco, config_, dim, grad_coefficients, grad_durations);
  }
  return terms;
}

template <int kDim>
void CostEvaluator::AddSampledTerms(const Minco& minco, CostTerms* terms,
                                    Eigen::MatrixXd* grad_coefficients,
                                    Eigen::VectorXd* grad_durations) const {
  using Vec = Eigen::Matrix<double, kDim, 1>;
  const int m = minco.piece_count();
  const bool want_gradient = grad_coefficients != nullptr;
  const int samples = config_.samples_per_piece;
  const double v_max_sq = config_.max_speed_mps * config_.max_speed_mps;
  const double a_max_sq = config_.max_acceleration_mps2 * config_.max_acceleration_mps2;
  const auto& coefficients = minco.coefficients();
  Eigen::Vector3d point = Eigen::Vector3d::Constant(altitude_m_);
  Eigen::Vector3d distance_gradient;

  for (int i = 0; i < m; ++i) {
    const double duration = minco.durations_s()(i);
    const auto piece = coefficients.middleRows(6 * i, 6);
    const double step = duration / samples;
    for (int j = 0; j <= samples; ++j) {
      const double s = static_cast<double>(j) / samples;
      const double t = s * duration;
      const double weight = (j == 0 || j == samples) ? 0.5 * step : step;
      Eigen::Matrix<double, 6, 1> b0, b1, b2;
      MonomialBases012(t, &b0, &b1, &b2);
      const Vec pos = piece.transpose() * b0;
      const Vec vel = piece.transpose() * b1;
      const Vec acc = piece.transpose() * b2;

      point.head<kDim>() = pos;
      const double distance = map_->Distance(point, want_gradient ? &distance_gradient : nullptr);
      double d_obstacle;
      const double obstacle = Penalty(config_.safe_distance_m - distance, &d_obstacle);
      double d_speed;
      const double speed = Penalty(vel.squaredNorm() - v_max_sq, &d_speed);
      double d_accel = 0, accel = 0;
      if (config_.max_acceleration_mps2 > 0) accel = Penalty(acc.squaredNorm() - a_max_sq, &d_accel);

      const double dynamics = speed + accel;
      terms->obstacle += weight * obstacle;
      terms->dynamics += weight * dynamics;
      if (!want_gradient) continue;

      // Weighted integrand and its derivatives with respect to position, velocity and
      // acceleration at the sample.
      const double integrand =
          config_.weight_obstacle * obstacle + config_.weight_dynamics * dynamics;
      if (integrand == 0) continue;
      const Vec grad_pos =
          -config_.weight_obstacle * d_obstacle * distance_gradient.head<kDim>();
      const Vec grad_vel = config_.weight_dynamics * d_speed * 2.0 * vel;
      const Vec grad_acc = config_.weight_dynamics * d_accel * 2.0 * acc;
      grad_coefficients->middleRows(6 * i, 6) +=
          weight * (b0 * grad_pos.transpose() + b1 * grad_vel.transpose() +
                    b2 * grad_acc.transpose());
      // The sample time t = s T_i moves with T_i, and so does the trapezoid weight.
      double time_derivative = grad_pos.dot(vel) + grad_vel.dot(acc);
      if (d_accel != 0) {
        const Vec jerk = piece.transpose() * MonomialBasis(t, 3);
        time_derivative += grad_acc.dot(jerk);
      }
      (*grad_durations)(i) += integrand * weight / duration + weight * s * time_derivative;
    }
  }
}

}  // namespace warmstart::optimizer
