#include "optimizer/cost.h"

#include <algorithm>
#include <vector>

#include "common/trajectory.h"

namespace warmstart::optimizer {

CostTerms CostEvaluator::Evaluate(const Minco& minco, Eigen::MatrixXd* grad_coefficients,
                                  Eigen::VectorXd* grad_durations) const {
  return minco.dimension() == 2 ? EvaluateFixed<2>(minco, grad_coefficients, grad_durations)
                                : EvaluateFixed<3>(minco, grad_coefficients, grad_durations);
}

namespace {

// Penalty value and derivative for a violation x.
double Penalty(const CostConfig& config, double x, double* derivative) {
  if (x <= 0) {
    *derivative = 0;
    return 0;
  }
  if (config.penalty == PenaltyKind::kCubic) {
    *derivative = 3 * x * x;
    return x * x * x;
  }
  const double mu = config.smoothing;
  if (x < mu) {
    const double r = x / mu;
    *derivative = r * r * (3 * mu - 2 * x) / mu;  // d/dx of (mu - x/2) r^3
    return (mu - 0.5 * x) * r * r * r;
  }
  *derivative = 1;
  return x - 0.5 * mu;
}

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
inline void MonomialBases012(double t, Eigen::Matrix<double, 6, 1>* b0,
                             Eigen::Matrix<double, 6, 1>* b1, Eigen::Matrix<double, 6, 1>* b2) {
  const double t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  *b0 << 1.0, t, t2, t3, t4, t5;
  *b1 << 0.0, 1.0, 2.0 * t, 3.0 * t2, 4.0 * t3, 5.0 * t4;
  *b2 << 0.0, 0.0, 2.0, 6.0 * t, 12.0 * t2, 20.0 * t3;
}

// Column d of P^T b for one piece's coefficients P (6 x D): the six products summed as
// (c0 + c2 + c4) + (c1 + c3 + c5), in that order. This is the order in which Eigen's
// matrix-vector product on two-wide packets (SSE2, the build's target) sums them, so the
// fixed-size path gives the same values as the general product it replaces.
template <int kDim>
inline double PieceDot(const Eigen::Matrix<double, 6, kDim>& p, int d,
                       const Eigen::Matrix<double, 6, 1>& b) {
  return (p(0, d) * b(0) + p(2, d) * b(2) + p(4, d) * b(4)) +
         (p(1, d) * b(1) + p(3, d) * b(3) + p(5, d) * b(5));
}

template <int kDim>
inline Eigen::Matrix<double, kDim, 1> PieceValue(const Eigen::Matrix<double, 6, kDim>& p,
                                                 const Eigen::Matrix<double, 6, 1>& b) {
  Eigen::Matrix<double, kDim, 1> v;
  for (int d = 0; d < kDim; ++d) v(d) = PieceDot<kDim>(p, d, b);
  return v;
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

namespace {

// What the sample loop keeps of one sample between computing its state and using the map's
// distance there.
template <int kDim>
struct PieceSample {
  Eigen::Matrix<double, 6, 1> b0, b1, b2;  // monomial bases of orders 0, 1, 2 at its time
  Eigen::Matrix<double, kDim, 1> vel, acc;
};

// Per-thread buffers of the sample loop for `intervals` sub-intervals a piece, reused while
// that count stays; `fractions` holds the sample times as fractions j / intervals of a piece.
template <int kDim>
struct SampleBuffers {
  int intervals = -1;
  std::vector<double> fractions;
  std::vector<PieceSample<kDim>> samples;
  std::vector<Eigen::Vector3d> points, gradients;
  std::vector<double> distances;

  static SampleBuffers& ForThread(int intervals) {
    thread_local SampleBuffers buffers;
    if (buffers.intervals != intervals) {
      const int count = intervals + 1;
      buffers.intervals = intervals;
      buffers.fractions.resize(count);
      for (int j = 0; j < count; ++j) buffers.fractions[j] = static_cast<double>(j) / intervals;
      buffers.samples.resize(count);
      buffers.points.resize(count);
      buffers.gradients.resize(count);
      buffers.distances.resize(count);
    }
    return buffers;
  }
};

// The samples of piece i: their count, and each one's time, weight and fraction.
struct PieceSampling {
  int count = 0;
  double duration = 0;
  double step = 0;   // trapezoid: T_i / K; fixed_step: sample_step_s
  int intervals = 0; // trapezoid: K; fixed_step: N_i
  bool trapezoid = true;
  const std::vector<double>* fractions = nullptr;  // trapezoid: j / K

  double Time(int j) const { return trapezoid ? (*fractions)[j] * duration : j * step; }
  // Trapezoid: half weight at both ends of the K sub-intervals; fixed_step (the reference's
  // omega): half at the first and the last of the N_i samples.
  double Weight(int j) const {
    const int last = trapezoid ? intervals : count - 1;
    return (j == 0 || j == last) ? 0.5 * step : step;
  }
};

// The samples of a piece of `duration` s (their fractions are the caller's to set).
PieceSampling SamplingOfPiece(const CostConfig& config, double duration) {
  const bool trapezoid = config.sampling == SampleRule::kTrapezoid;
  PieceSampling plan;
  plan.duration = duration;
  plan.trapezoid = trapezoid;
  if (trapezoid) {
    plan.intervals = config.samples_per_piece;
    plan.count = plan.intervals + 1;
    plan.step = plan.duration / plan.intervals;
  } else {
    plan.intervals = static_cast<int>(plan.duration / config.sample_step_s);
    plan.count = plan.intervals;
    plan.step = config.sample_step_s;
  }
  return plan;
}

// The sub-intervals of one set of buffers for the whole evaluation, large enough for every piece
// (fixed_step: the most samples any piece has; its fractions go unused).
int BufferIntervals(const CostConfig& config, const Minco& minco) {
  int buffer_intervals = config.samples_per_piece;
  if (config.sampling != SampleRule::kTrapezoid) {
    buffer_intervals = 1;
    for (int i = 0; i < minco.piece_count(); ++i) {
      buffer_intervals =
          std::max(buffer_intervals, SamplingOfPiece(config, minco.durations_s()(i)).count);
    }
  }
  return buffer_intervals;
}

// The states at the samples of one piece (coefficients `piece`): bases, velocities and
// accelerations into buffers->samples, positions (z = altitude_m in 2D) into buffers->points.
template <int kDim>
void SamplePiece(const Eigen::Matrix<double, 6, kDim>& piece, const PieceSampling& plan,
                 double altitude_m, SampleBuffers<kDim>* buffers) {
  for (int j = 0; j < plan.count; ++j) {
    const double t = plan.Time(j);
    PieceSample<kDim>& sample = buffers->samples[j];
    MonomialBases012(t, &sample.b0, &sample.b1, &sample.b2);
    Eigen::Vector3d& point = buffers->points[j];
    point = Eigen::Vector3d::Constant(altitude_m);
    point.head<kDim>() = PieceValue<kDim>(piece, sample.b0);
    sample.vel = PieceValue<kDim>(piece, sample.b1);
    sample.acc = PieceValue<kDim>(piece, sample.b2);
  }
}

// The penalties at one sample and their derivatives with respect to the violations.
struct SamplePenalties {
  double obstacle = 0, d_obstacle = 0;
  double speed = 0, d_speed = 0;
  double accel = 0, d_accel = 0;  // 0 unless an acceleration limit is set
};

SamplePenalties PenaltiesAt(const CostConfig& config, double obstacle_violation,
                            double speed_violation, double accel_violation) {
  SamplePenalties p;
  p.obstacle = Penalty(config, obstacle_violation, &p.d_obstacle);
  p.speed = Penalty(config, speed_violation, &p.d_speed);
  if (config.max_acceleration_mps2 > 0) p.accel = Penalty(config, accel_violation, &p.d_accel);
  return p;
}

// Adds sample j's share of the gradient (weighted integrand `integrand`, map distance gradient
// `distance_gradient`) to the piece's coefficient rows and, unless the sample times are fixed
// (fixed_step with the exact time gradient), to dK/dT_i.
template <int kDim>
void AddSampleGradient(const CostConfig& config, const Eigen::Matrix<double, 6, kDim>& piece,
                       const PieceSampling& plan, int j, const PieceSample<kDim>& sample,
                       const SamplePenalties& p, const Eigen::Vector3d& distance_gradient,
                       double integrand, Eigen::Matrix<double, 6, kDim>* piece_gradient,
                       double* grad_duration) {
  using Vec = Eigen::Matrix<double, kDim, 1>;
  const Vec& vel = sample.vel;
  const Vec& acc = sample.acc;
  const double weight = plan.Weight(j);
  // The integrand's derivatives with respect to position, velocity and acceleration.
  const Vec grad_pos = -config.weight_obstacle * p.d_obstacle * distance_gradient.head<kDim>();
  const Vec grad_vel = config.weight_dynamics * p.d_speed * 2.0 * vel;
  const Vec grad_acc = config.weight_dynamics * p.d_accel * 2.0 * acc;
  *piece_gradient +=
      weight * (sample.b0 * grad_pos.transpose() + sample.b1 * grad_vel.transpose() +
                sample.b2 * grad_acc.transpose());
  const bool reference_time_gradient = config.time_gradient == TimeGradient::kReference;
  if (!plan.trapezoid && !reference_time_gradient) return;  // fixed times: no explicit term
  // The rate of change of the integrand along the trajectory at the sample.
  double time_derivative = grad_pos.dot(vel) + grad_vel.dot(acc);
  if (p.d_accel != 0) {
    const Vec jerk = PieceValue<kDim>(piece, MonomialBasis(plan.Time(j), 3));
    time_derivative += grad_acc.dot(jerk);
  }
  if (plan.trapezoid) {
    // The sample time t = s T_i moves with T_i, and so does the trapezoid weight.
    const double s = (*plan.fractions)[j];
    *grad_duration += integrand * weight / plan.duration + weight * s * time_derivative;
  } else {
    // The reference's formula: the trapezoid's, with dt in place of T_i / N_i.
    const double omega = weight / plan.step;
    const double n = plan.intervals;
    *grad_duration += integrand * omega / n + weight * (j / n) * time_derivative;
  }
}

}  // namespace

template <int kDim>
void CostEvaluator::AddSampledTerms(const Minco& minco, CostTerms* terms,
                                    Eigen::MatrixXd* grad_coefficients,
                                    Eigen::VectorXd* grad_durations) const {
  const int m = minco.piece_count();
  const bool want_gradient = grad_coefficients != nullptr;
  const double v_max_sq = config_.max_speed_mps * config_.max_speed_mps;
  const double a_max_sq = config_.max_acceleration_mps2 * config_.max_acceleration_mps2;
  const auto& coefficients = minco.coefficients();
  SampleBuffers<kDim>& buffers = SampleBuffers<kDim>::ForThread(BufferIntervals(config_, minco));

  for (int i = 0; i < m; ++i) {
    PieceSampling plan = SamplingOfPiece(config_, minco.durations_s()(i));
    if (plan.count == 0) continue;
    plan.fractions = &buffers.fractions;
    const Eigen::Matrix<double, 6, kDim> piece = coefficients.middleRows(6 * i, 6);
    // The states at the piece's samples, then the map's distances there in one query.
    SamplePiece<kDim>(piece, plan, altitude_m_, &buffers);
    map_->Distances(buffers.points.data(), plan.count, buffers.distances.data(),
                    want_gradient ? buffers.gradients.data() : nullptr);
    // The piece's rows of the coefficient gradient: only its own samples add to them, so they
    // are summed here and stored once.
    Eigen::Matrix<double, 6, kDim> piece_gradient = Eigen::Matrix<double, 6, kDim>::Zero();
    bool piece_gradient_used = false;
    for (int j = 0; j < plan.count; ++j) {
      const PieceSample<kDim>& sample = buffers.samples[j];
      const double weight = plan.Weight(j);
      const SamplePenalties p =
          PenaltiesAt(config_, config_.safe_distance_m - buffers.distances[j],
                      sample.vel.squaredNorm() - v_max_sq, sample.acc.squaredNorm() - a_max_sq);
      const double dynamics = p.speed + p.accel;
      terms->obstacle += weight * p.obstacle;
      terms->dynamics += weight * dynamics;
      if (!want_gradient) continue;
      const double integrand =
          config_.weight_obstacle * p.obstacle + config_.weight_dynamics * dynamics;
      if (integrand == 0) continue;
      AddSampleGradient<kDim>(config_, piece, plan, j, sample, p, buffers.gradients[j], integrand,
                              &piece_gradient, &(*grad_durations)(i));
      piece_gradient_used = true;
    }
    if (piece_gradient_used) grad_coefficients->middleRows(6 * i, 6) = piece_gradient;
  }
}

}  // namespace warmstart::optimizer
