#pragma once

// The objective L-BFGS minimises for one guess (Objective: packing of waypoints and durations into
// the solver's variables, cost and gradient, the counts and history SolveStats reports), and the
// set-up every solve of a guess shares: the guess check and the reference distance grid.

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "optimizer/minco.h"
#include "optimizer/optimizer.h"
#include "optimizer/reference_grid.h"

namespace warmstart::optimizer {

// The D x 3 boundary matrix (position, velocity, acceleration) of a state for Minco.
Eigen::MatrixXd BoundaryMatrix(const State& state, int dimension);

// The objective seen by L-BFGS: x = [vec(Q) (column-major, D x (M-1)); tau (M)] or, for a
// spatial-only solve, x = vec(Q) with the durations held fixed.
class Objective {
 public:
  Objective(const PlanningProblem& problem, const OptimizerConfig& config,
            const Eigen::VectorXd& fixed_durations_s)
      : problem_(problem),
        config_(config),
        evaluator_(config.cost, problem.map, problem.start.position.z()),
        fixed_durations_s_(fixed_durations_s) {
    minco_.SetConditions(BoundaryMatrix(problem.start, problem.dimension),
                         BoundaryMatrix(problem.target, problem.dimension), problem.piece_count);
  }

  int waypoint_count() const { return problem_.dimension * (problem_.piece_count - 1); }

  Eigen::VectorXd Pack(const InitialGuess& guess) const {
    Eigen::VectorXd x(waypoint_count() + (config_.optimize_durations ? problem_.piece_count : 0));
    x.head(waypoint_count()) = Eigen::Map<const Eigen::VectorXd>(guess.waypoints.data(),
                                                                 waypoint_count());
    if (config_.optimize_durations) {
      for (int i = 0; i < problem_.piece_count; ++i) {
        x(waypoint_count() + i) = config_.time_map.Tau(guess.durations_s(i));
      }
    }
    return x;
  }

  InitialGuess Unpack(const Eigen::VectorXd& x) const {
    InitialGuess guess;
    UnpackInto(x, &guess);
    return guess;
  }

  // Unpack into `guess`, reusing its storage.
  void UnpackInto(const Eigen::VectorXd& x, InitialGuess* guess) const {
    guess->waypoints = Eigen::Map<const Eigen::MatrixXd>(x.data(), problem_.dimension,
                                                         problem_.piece_count - 1);
    if (config_.optimize_durations) {
      guess->durations_s.resize(problem_.piece_count);
      for (int i = 0; i < problem_.piece_count; ++i) {
        guess->durations_s(i) = config_.time_map.Duration(x(waypoint_count() + i));
      }
    } else {
      guess->durations_s = fixed_durations_s_;
    }
  }

  // Cost and gradient at x. A trial point with a non-finite cost or gradient (a line search
  // overshooting by orders of magnitude) reads as +inf so that the line search steps back; it
  // is counted, and never becomes an iterate.
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    ++evaluations_;
    const CostTerms terms = EvaluateAt(x, &grad);
    CountFirstLineSearch(x, grad);
    if (!std::isfinite(terms.total) || !grad.allFinite()) {
      ++non_finite_evaluations_;
      grad.setZero(x.size());
      return std::numeric_limits<double>::infinity();
    }
    if (terms.total < best_cost_) {
      best_cost_ = terms.total;
      best_x_ = x;
      ++improvements_;
    }
    if (evaluations_ == 1) RecordIterate(terms.total, grad);  // both solvers evaluate x0 first
    return terms.total;
  }

  // The history the iterates go into (null: none recorded).
  void RecordInto(IterationHistory* history) { history_ = history; }
  void RecordIterate(double cost, const Eigen::VectorXd& grad) {
    if (history_ == nullptr) return;
    history_->cost.push_back(cost);
    history_->gradient_norm.push_back(grad.norm());
  }

  CostTerms EvaluateAt(const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    // The buffers are members so that an evaluation allocates nothing once they have grown.
    UnpackInto(x, &params_);
    minco_.SetParameters(params_.waypoints, params_.durations_s);
    const CostTerms terms =
        evaluator_.Evaluate(minco_, grad ? &grad_c_ : nullptr, grad ? &grad_t_explicit_ : nullptr);
    if (!grad) return terms;
    minco_.PropagateGradient(grad_c_, grad_t_explicit_, &grad_q_, &grad_t_,
                             config_.cost.time_gradient == TimeGradient::kReference);
    grad->resize(x.size());
    grad->head(waypoint_count()) =
        Eigen::Map<const Eigen::VectorXd>(grad_q_.data(), waypoint_count());
    if (config_.optimize_durations) {
      for (int i = 0; i < problem_.piece_count; ++i) {
        const double tau = x(waypoint_count() + i);
        (*grad)(waypoint_count() + i) = grad_t_(i) * config_.time_map.Derivative(tau);
      }
    }
    return terms;
  }

  // L-BFGS evaluates x0 first, then its first line search tries points x0 - step g0: they are
  // counted until a point leaves that ray (the second iteration's direction).
  void CountFirstLineSearch(const Eigen::VectorXd& x, const Eigen::VectorXd& grad) {
    if (evaluations_ == 1) {
      x0_ = x;
      g0_ = grad;
      initial_gradient_norm_ = grad.norm();
      return;
    }
    if (!on_first_ray_) return;
    const Eigen::VectorXd step = x - x0_;
    const double along = -step.dot(g0_);
    on_first_ray_ = initial_gradient_norm_ > 0 && along > 0 &&
                    std::abs(along - step.norm() * initial_gradient_norm_) <= 1e-9 * along;
    if (on_first_ray_) ++first_line_search_evaluations_;
  }

  // FirstStep::kScaled: every line search after the first starts at the previous accepted step
  // times the ratio of the previous and the current directional derivatives.
  void ScaleFirstStep(double slope, double* step) const {
    if (line_searches_ > 0 && previous_slope_ < 0 && slope < 0) {
      *step = previous_step_ * previous_slope_ / slope;
    }
  }
  void RememberStep(double step, double slope) {
    ++line_searches_;
    previous_step_ = step;
    previous_slope_ = slope;
  }

  double initial_gradient_norm() const { return initial_gradient_norm_; }
  int first_line_search_evaluations() const { return first_line_search_evaluations_; }
  int evaluations() const { return evaluations_; }
  int non_finite_evaluations() const { return non_finite_evaluations_; }
  int improvements() const { return improvements_; }
  const Eigen::VectorXd& best_x() const { return best_x_; }

 private:
  const PlanningProblem& problem_;
  const OptimizerConfig& config_;
  CostEvaluator evaluator_;
  Eigen::VectorXd fixed_durations_s_;
  Minco minco_;
  InitialGuess params_;
  Eigen::MatrixXd grad_c_, grad_q_;
  Eigen::VectorXd grad_t_explicit_, grad_t_;
  int evaluations_ = 0;
  int non_finite_evaluations_ = 0;
  Eigen::VectorXd x0_, g0_;
  double initial_gradient_norm_ = 0;
  bool on_first_ray_ = true;
  int first_line_search_evaluations_ = 0;
  int improvements_ = 0;
  int line_searches_ = 0;
  double previous_step_ = 0, previous_slope_ = 0;
  double best_cost_ = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x_;
  IterationHistory* history_ = nullptr;
};

// Checks shape and finiteness; moves durations strictly inside the time bounds (when they are
// optimized) and counts how many moved. Returns an error message, empty when valid.
std::string PrepareGuess(const PlanningProblem& problem, const OptimizerConfig& config,
                         InitialGuess* guess, int* clamped);

// Under `distance: reference_grid`, builds the grid the solve of `guess` reads into *grid and
// points problem->map at it; otherwise leaves both alone.
void UseReferenceGrid(const OptimizerConfig& config, const InitialGuess& guess,
                      PlanningProblem* problem, std::optional<ReferenceDistanceGrid>* grid);

}  // namespace warmstart::optimizer
