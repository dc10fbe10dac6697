#include "optimizer/lbfgs_runs.h"

#include <algorithm>
#include <exception>

#include <LBFGS.h>

#include "optimizer/scipy_lbfgsb.h"

namespace warmstart::optimizer {

namespace {

// An LBFGSpp line search that hands each iterate it accepts to the objective's history (a no-op
// unless one is recorded). LBFGSpp's solver has no callback; every iteration is one line search.
template <template <class> class Inner>
struct Traced {
  template <class Scalar>
  class Search {
   public:
    using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    template <class Foo>
    static void LineSearch(Foo& f, Scalar& fx, Vector& x, Vector& grad, Scalar& step,
                           const Vector& drt, const Vector& xp,
                           const LBFGSpp::LBFGSParam<Scalar>& param) {
      Inner<Scalar>::LineSearch(f, fx, x, grad, step, drt, xp, param);
      f.RecordIterate(fx, grad);
    }
  };
};

// An LBFGSpp line search whose first trial step is scaled (FirstStep::kScaled).
template <template <class> class Inner>
struct ScaledFirstStep {
  template <class Scalar>
  class Search {
   public:
    using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
    template <class Foo>
    static void LineSearch(Foo& f, Scalar& fx, Vector& x, Vector& grad, Scalar& step,
                           const Vector& drt, const Vector& xp,
                           const LBFGSpp::LBFGSParam<Scalar>& param) {
      const Scalar slope = grad.dot(drt);
      f.ScaleFirstStep(slope, &step);
      Inner<Scalar>::LineSearch(f, fx, x, grad, step, drt, xp, param);
      f.RememberStep(step, slope);
    }
  };
};

template <template <class> class LineSearch>
int RunLbfgs(const SolverConfig& solver, int linesearch_condition, Objective& objective,
             Eigen::VectorXd& x, double& fx) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = solver.memory;
  param.epsilon = solver.gradient_tolerance;
  param.epsilon_rel = 0;
  param.past = solver.past;
  param.delta = solver.relative_cost_tolerance;
  param.max_iterations = solver.max_iterations;
  param.max_linesearch = solver.max_line_search;
  param.linesearch = linesearch_condition;
  LBFGSpp::LBFGSSolver<double, LineSearch> lbfgs(param);
  return lbfgs.minimize(objective, x, fx);
}

template <template <class> class Bracketing, template <class> class Backtracking,
          template <class> class NocedalWright>
int RunLbfgsWith(const SolverConfig& solver, Objective& objective, Eigen::VectorXd& x,
                 double& fx) {
  switch (solver.line_search) {
    case LineSearchKind::kBacktrackingArmijo:
      return RunLbfgs<Backtracking>(solver, LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_ARMIJO,
                                    objective, x, fx);
    case LineSearchKind::kBacktrackingWolfe:
      return RunLbfgs<Backtracking>(solver, LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_WOLFE,
                                    objective, x, fx);
    case LineSearchKind::kBracketing:
      return RunLbfgs<Bracketing>(solver, LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_WOLFE, objective,
                                  x, fx);
    case LineSearchKind::kNocedalWright:
      return RunLbfgs<NocedalWright>(solver, LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE,
                                     objective, x, fx);
  }
  return 0;
}

int RunConfiguredLbfgs(const SolverConfig& solver, Objective& objective, Eigen::VectorXd& x,
                       double& fx) {
  if (solver.first_step == FirstStep::kScaled) {
    return RunLbfgsWith<Traced<ScaledFirstStep<LBFGSpp::LineSearchBracketing>::Search>::Search,
                        Traced<ScaledFirstStep<LBFGSpp::LineSearchBacktracking>::Search>::Search,
                        Traced<ScaledFirstStep<LBFGSpp::LineSearchNocedalWright>::Search>::Search>(
        solver, objective, x, fx);
  }
  return RunLbfgsWith<Traced<LBFGSpp::LineSearchBracketing>::Search,
                      Traced<LBFGSpp::LineSearchBacktracking>::Search,
                      Traced<LBFGSpp::LineSearchNocedalWright>::Search>(solver, objective, x, fx);
}

}  // namespace

bool RunLbfgspp(const SolverConfig& solver, Objective& objective, Eigen::VectorXd* x,
                double* fx, SolveStats* stats) {
  try {
    if (x->size() > 0) {
      stats->iterations = RunConfiguredLbfgs(solver, objective, *x, *fx);
    }
    stats->status = SolveStatus::kConverged;
  } catch (const std::exception& e) {
    // LBFGSpp may leave x at a rejected trial point: take the best iterate seen instead.
    stats->status = SolveStatus::kLineSearchFailed;
    stats->stop_reason = StopReason::kLineSearchFailed;
    stats->message = e.what();
    stats->iterations = std::max(0, objective.improvements() - 1);
    *x = objective.best_x();
    return true;
  }
  return false;
}

void RunScipyLbfgsb(const SolverConfig& solver, bool record_history, Objective& objective,
                    Eigen::VectorXd* x, double* fx, SolveStats* stats) {
  ScipyLbfgsbSettings settings;
  settings.memory = solver.memory;
  settings.max_iterations = solver.max_iterations;
  settings.ftol = solver.relative_cost_tolerance;
  settings.pgtol = solver.gradient_tolerance;
  settings.max_line_search = solver.max_line_search;
  settings.scaled_first_step = solver.first_step == FirstStep::kScaled;
  IterateCallback on_iterate;
  if (record_history) {
    on_iterate = [&objective](double f, const Eigen::VectorXd& g) {
      objective.RecordIterate(f, g);
    };
  }
  const ScipyLbfgsbResult run = MinimizeScipyLbfgsb(
      [&objective](const Eigen::VectorXd& at, Eigen::VectorXd& grad) {
        return objective(at, grad);
      },
      settings, x, fx, on_iterate);
  stats->iterations = run.iterations;
  stats->stop_reason = run.reason;
  stats->message = run.message;
  stats->status = run.reason == StopReason::kLineSearchFailed ? SolveStatus::kLineSearchFailed
                  : run.reason == StopReason::kMaxIterations  ? SolveStatus::kMaxIterations
                                                              : SolveStatus::kConverged;
}

StopReason LbfgsppStopReason(const SolverConfig& solver, int iterations, double gradient_norm) {
  if (gradient_norm <= solver.gradient_tolerance) return StopReason::kGradient;
  if (iterations >= solver.max_iterations) return StopReason::kMaxIterations;
  return StopReason::kRelativeCost;
}

}  // namespace warmstart::optimizer
