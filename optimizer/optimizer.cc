#include "optimizer/optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "common/cpu_time.h"
#include "optimizer/lbfgs_runs.h"
#include "optimizer/objective.h"
#include "optimizer/reference_grid.h"

namespace warmstart::optimizer {

namespace {

void Fail(SolveStats* stats, SolveStatus status, StopReason reason, std::string message) {
  stats->status = status;
  stats->stop_reason = reason;
  stats->message = std::move(message);
}

// After the solver: the cost and gradient at the point it returned, the end of the history,
// LBFGSpp's stop reason, the solution and its trajectory.
void FinishAtReturnedPoint(const OptimizerConfig& config, bool record_history,
                           bool returned_best_seen, const PlanningProblem& problem,
                           Objective& objective, const Eigen::VectorXd& x,
                           CandidateResult* result) {
  SolveStats& stats = result->stats;
  Eigen::VectorXd grad;
  stats.final = objective.EvaluateAt(x, &grad);
  if (!std::isfinite(stats.final.total) || !grad.allFinite()) {
    return Fail(&stats, SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "the final cost or its gradient is non-finite");
  }
  // The history ends at the returned point (also for an empty x, which is never evaluated).
  if (returned_best_seen || (record_history && stats.history.empty())) {
    objective.RecordIterate(stats.final.total, grad);
  }
  if (config.solver.algorithm == SolverAlgorithm::kLbfgspp &&
      stats.status == SolveStatus::kConverged) {
    stats.stop_reason = LbfgsppStopReason(config.solver, stats.iterations, grad.norm());
    if (stats.stop_reason == StopReason::kMaxIterations) stats.status = SolveStatus::kMaxIterations;
  }
  result->solution = objective.Unpack(x);
  result->trajectory = MakeTrajectory(problem, result->solution);
}

// MincoOptimizer::Solve without its clocks.
void SolveGuess(const OptimizerConfig& config, bool record_history,
                const PlanningProblem& problem_in, const InitialGuess& guess_in,
                CandidateResult* result) {
  SolveStats& stats = result->stats;
  InitialGuess guess = guess_in;
  const std::string invalid = PrepareGuess(problem_in, config, &guess, &stats.clamped_durations);
  if (!invalid.empty()) {
    return Fail(&stats, SolveStatus::kInvalidInput, StopReason::kInvalidInput, invalid);
  }

  PlanningProblem problem = problem_in;
  std::optional<ReferenceDistanceGrid> grid;
  UseReferenceGrid(config, guess, &problem, &grid);

  Objective objective(problem, config, guess.durations_s);
  if (record_history) objective.RecordInto(&stats.history);
  Eigen::VectorXd x = objective.Pack(guess);
  stats.initial = objective.EvaluateAt(x, nullptr);
  if (!std::isfinite(stats.initial.total)) {
    return Fail(&stats, SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "the initial guess has a non-finite cost");
  }

  double fx = 0;
  bool returned_best_seen = false;  // x is not the last iterate (LBFGSpp threw)
  if (config.solver.algorithm == SolverAlgorithm::kScipyLbfgsb) {
    RunScipyLbfgsb(config.solver, record_history, objective, &x, &fx, &stats);
    if (stats.stop_reason == StopReason::kNonFinite) {
      return Fail(&stats, SolveStatus::kNonFiniteCost, StopReason::kNonFinite, stats.message);
    }
  } else {
    returned_best_seen = RunLbfgspp(config.solver, objective, &x, &fx, &stats);
  }
  stats.evaluations = objective.evaluations();
  stats.non_finite_evaluations = objective.non_finite_evaluations();
  stats.initial_gradient_norm = objective.initial_gradient_norm();
  stats.first_line_search_evaluations = objective.first_line_search_evaluations();
  if (objective.best_x().size() != x.size()) {  // no finite evaluation at all
    return Fail(&stats, SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "every evaluation of the cost or its gradient was non-finite");
  }
  FinishAtReturnedPoint(config, record_history, returned_best_seen, problem, objective, x, result);
}

}  // namespace

CandidateResult MincoOptimizer::Solve(const PlanningProblem& problem_in,
                                      const InitialGuess& guess_in) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuMs();
  CandidateResult result;
  SolveGuess(config_, record_history_, problem_in, guess_in, &result);
  SolveStats& stats = result.stats;
  stats.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start)
          .count();
  stats.cpu_ms = ThreadCpuMs() - cpu_start;
  return result;
}

OptimizeResult MincoOptimizer::Optimize(const PlanningProblem& problem,
                                        const std::vector<InitialGuess>& guesses) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuMs();
  OptimizeResult result;
  for (const auto& guess : guesses) {
    result.candidates.push_back(Solve(problem, guess));
    const auto& candidate = result.candidates.back();
    if (!candidate.stats.ok()) continue;
    if (result.best_index < 0 ||
        candidate.stats.final.total < result.best().stats.final.total) {
      result.best_index = static_cast<int>(result.candidates.size()) - 1;
    }
  }
  result.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start)
          .count();
  result.cpu_ms = ThreadCpuMs() - cpu_start;
  return result;
}

CostTerms MincoOptimizer::Evaluate(const PlanningProblem& problem,
                                   const InitialGuess& guess_in) const {
  InitialGuess guess = guess_in;
  int clamped = 0;
  const std::string invalid = PrepareGuess(problem, config_, &guess, &clamped);
  if (!invalid.empty()) {
    CostTerms bad;
    bad.total = std::numeric_limits<double>::quiet_NaN();
    return bad;
  }
  PlanningProblem problem_with_grid = problem;
  std::optional<ReferenceDistanceGrid> grid;
  UseReferenceGrid(config_, guess, &problem_with_grid, &grid);
  Objective objective(problem_with_grid, config_, guess.durations_s);
  return objective.EvaluateAt(objective.Pack(guess), nullptr);
}

Trajectory MakeTrajectory(const PlanningProblem& problem, const InitialGuess& solution) {
  Minco minco;
  minco.SetConditions(BoundaryMatrix(problem.start, problem.dimension),
                      BoundaryMatrix(problem.target, problem.dimension), problem.piece_count);
  minco.SetParameters(solution.waypoints, solution.durations_s);
  std::vector<PolynomialPiece> pieces(problem.piece_count);
  for (int i = 0; i < problem.piece_count; ++i) {
    pieces[i].duration_s = solution.durations_s(i);
    pieces[i].coefficients.setZero();
    pieces[i].coefficients.topRows(problem.dimension) =
        minco.coefficients().middleRows(6 * i, 6).transpose();
    if (problem.dimension == 2) pieces[i].coefficients(2, 0) = problem.start.position.z();
  }
  return Trajectory(std::move(pieces));
}

}  // namespace warmstart::optimizer
