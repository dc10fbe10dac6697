#include "optimizer/optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <LBFGS.h>

#include "common/cpu_time.h"
#include "optimizer/packed_objective.h"
#include "optimizer/reference_grid.h"
#include "optimizer/scipy_lbfgsb.h"

namespace warmstart::optimizer {

const char* ToString(SolveStatus status) {
  static const EnumNames<SolveStatus> names = {
      {SolveStatus::kConverged, "converged"},
      {SolveStatus::kMaxIterations, "max_iterations"},
      {SolveStatus::kLineSearchFailed, "line_search_failed"},
      {SolveStatus::kInvalidInput, "invalid_input"},
      {SolveStatus::kNonFiniteCost, "non_finite_cost"}};
  return names.Name(status);
}

const EnumNames<LineSearchKind>& LineSearchKindNames() {
  static const EnumNames<LineSearchKind> names = {
      {LineSearchKind::kBracketing, "bracketing"},
      {LineSearchKind::kBacktrackingArmijo, "backtracking_armijo"},
      {LineSearchKind::kBacktrackingWolfe, "backtracking_wolfe"},
      {LineSearchKind::kNocedalWright, "nocedal_wright"}};
  return names;
}

const EnumNames<PenaltyKind>& PenaltyKindNames() {
  static const EnumNames<PenaltyKind> names = {{PenaltyKind::kCubic, "cubic"},
                                               {PenaltyKind::kSmoothedL1, "smoothed_l1"}};
  return names;
}

const char* ToString(LineSearchKind kind) { return LineSearchKindNames().Name(kind); }

const EnumNames<StopReason>& StopReasonNames() {
  static const EnumNames<StopReason> names = {{StopReason::kGradient, "gradient"},
                                              {StopReason::kRelativeCost, "relative_cost"},
                                              {StopReason::kMaxIterations, "max_iterations"},
                                              {StopReason::kLineSearchFailed, "line_search_failed"},
                                              {StopReason::kNonFinite, "non_finite"},
                                              {StopReason::kInvalidInput, "invalid_input"}};
  return names;
}

const char* ToString(StopReason reason) { return StopReasonNames().Name(reason); }

const EnumNames<SolverAlgorithm>& SolverAlgorithmNames() {
  static const EnumNames<SolverAlgorithm> names = {{SolverAlgorithm::kLbfgspp, "lbfgspp"},
                                                   {SolverAlgorithm::kScipyLbfgsb, "scipy_lbfgsb"}};
  return names;
}

const EnumNames<FirstStep>& FirstStepNames() {
  static const EnumNames<FirstStep> names = {{FirstStep::kUnit, "unit"},
                                             {FirstStep::kScaled, "scaled"}};
  return names;
}

const EnumNames<SampleRule>& SampleRuleNames() {
  static const EnumNames<SampleRule> names = {{SampleRule::kTrapezoid, "trapezoid"},
                                              {SampleRule::kFixedStep, "fixed_step"}};
  return names;
}

const EnumNames<DistanceSource>& DistanceSourceNames() {
  static const EnumNames<DistanceSource> names = {{DistanceSource::kMap, "map"},
                                                  {DistanceSource::kReferenceGrid, "reference_grid"}};
  return names;
}

const EnumNames<TimeGradient>& TimeGradientNames() {
  static const EnumNames<TimeGradient> names = {{TimeGradient::kExact, "exact"},
                                                {TimeGradient::kReference, "reference"}};
  return names;
}

const EnumNames<OptimizerPreset>& OptimizerPresetNames() {
  static const EnumNames<OptimizerPreset> names = {{OptimizerPreset::kDefault, "default"},
                                                   {OptimizerPreset::kReference, "reference"}};
  return names;
}

void ApplyPreset(OptimizerPreset preset, OptimizerConfig* config) {
  const CostConfig default_cost;
  CostConfig& cost = config->cost;
  config->preset = preset;
  if (preset == OptimizerPreset::kDefault) {
    config->solver = SolverConfig{};
    cost.sampling = default_cost.sampling;
    cost.sample_step_s = default_cost.sample_step_s;
    cost.distance = default_cost.distance;
    cost.distance_grid_resolution_m = default_cost.distance_grid_resolution_m;
    cost.time_gradient = default_cost.time_gradient;
    return;
  }
  // expert_planner.py's plan_once: minimize(method="L-BFGS-B", tol=1e-4, maxcor 10, maxls 20,
  // maxiter 15000); add_sampled_cost: delta_t 0.1; esdf.py: the 0.1 m grid.
  SolverConfig& solver = config->solver;
  solver = SolverConfig{};
  solver.algorithm = SolverAlgorithm::kScipyLbfgsb;
  solver.gradient_tolerance = 1e-4;
  solver.relative_cost_tolerance = 1e-4;
  solver.memory = 10;
  solver.max_line_search = 20;
  solver.max_iterations = 15000;
  cost.sampling = SampleRule::kFixedStep;
  cost.sample_step_s = 0.1;
  cost.distance = DistanceSource::kReferenceGrid;
  cost.distance_grid_resolution_m = 0.1;
  cost.time_gradient = TimeGradient::kReference;
}

namespace {

Eigen::MatrixXd BoundaryMatrix(const State& state, int dimension) {
  Eigen::MatrixXd m(dimension, 3);
  m.col(0) = state.position.head(dimension);
  m.col(1) = state.velocity.head(dimension);
  m.col(2) = state.acceleration.head(dimension);
  return m;
}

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

// Checks shape and finiteness; moves durations strictly inside the time bounds (when they are
// optimized) and counts how many moved. Returns an error message, empty when valid.
std::string PrepareGuess(const PlanningProblem& problem, const OptimizerConfig& config,
                         InitialGuess* guess, int* clamped) {
  const int m = problem.piece_count;
  if (guess->waypoints.rows() != problem.dimension || guess->waypoints.cols() != m - 1 ||
      guess->durations_s.size() != m) {
    return "guess has waypoints " + std::to_string(guess->waypoints.rows()) + "x" +
           std::to_string(guess->waypoints.cols()) + " and " +
           std::to_string(guess->durations_s.size()) + " durations; expected " +
           std::to_string(problem.dimension) + "x" + std::to_string(m - 1) + " and " +
           std::to_string(m);
  }
  if (!guess->waypoints.allFinite() || !guess->durations_s.allFinite()) {
    return "guess has non-finite values";
  }
  if ((guess->durations_s.array() <= 0).any()) return "guess has a duration <= 0";
  *clamped = 0;
  if (config.optimize_durations) {
    const double margin = 1e-3 * (config.time_map.max_s - config.time_map.min_s);
    for (int i = 0; i < m; ++i) {
      const double t = guess->durations_s(i);
      const double inside =
          std::clamp(t, config.time_map.min_s + margin, config.time_map.max_s - margin);
      if (inside != t) ++*clamped;
      guess->durations_s(i) = inside;
    }
  }
  return "";
}

}  // namespace

namespace {

// The reference grid's window: the box around the start, the target and the guess's waypoints,
// grown by this margin (see ReferenceDistanceGrid).
constexpr double kReferenceGridMarginM = 3.0;

AlignedBox ReferenceGridWindow(const PlanningProblem& problem, const InitialGuess& guess) {
  AlignedBox box;
  box.min = box.max = problem.start.position;
  auto grow = [&](const Eigen::Vector3d& p) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  };
  grow(problem.target.position);
  for (int k = 0; k < guess.waypoints.cols(); ++k) {
    Eigen::Vector3d p = problem.start.position;
    p.head(guess.waypoints.rows()) = guess.waypoints.col(k);
    grow(p);
  }
  box.min.array() -= kReferenceGridMarginM;
  box.max.array() += kReferenceGridMarginM;
  return box;
}

// Under `distance: reference_grid`, builds the grid the solve of `guess` reads into *grid and
// points problem->map at it; otherwise leaves both alone.
void UseReferenceGrid(const OptimizerConfig& config, const InitialGuess& guess,
                      PlanningProblem* problem, std::optional<ReferenceDistanceGrid>* grid) {
  if (config.cost.distance != DistanceSource::kReferenceGrid || problem->map == nullptr) return;
  grid->emplace(*problem->map, config.cost.distance_grid_resolution_m,
                problem->start.position.z(), ReferenceGridWindow(*problem, guess));
  problem->map = &**grid;
}

// The default solver's stop reason, read off its result: LBFGSpp returns after the gradient
// test, the relative cost test or the iteration limit, in that order, and says not which. The
// gradient test is repeated here; the cost test cannot be (its history is LBFGSpp's), so at the
// iteration limit the limit wins.
StopReason LbfgsppStopReason(const SolverConfig& solver, int iterations, double gradient_norm) {
  if (gradient_norm <= solver.gradient_tolerance) return StopReason::kGradient;
  if (iterations >= solver.max_iterations) return StopReason::kMaxIterations;
  return StopReason::kRelativeCost;
}

}  // namespace

CandidateResult MincoOptimizer::Solve(const PlanningProblem& problem_in,
                                      const InitialGuess& guess_in) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = ThreadCpuMs();
  CandidateResult result;
  SolveStats& stats = result.stats;
  auto finish = [&] {
    stats.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start)
            .count();
    stats.cpu_ms = ThreadCpuMs() - cpu_start;
    return result;
  };
  auto fail = [&](SolveStatus status, StopReason reason, std::string message) {
    stats.status = status;
    stats.stop_reason = reason;
    stats.message = std::move(message);
    return finish();
  };

  InitialGuess guess = guess_in;
  const std::string invalid = PrepareGuess(problem_in, config_, &guess, &stats.clamped_durations);
  if (!invalid.empty()) return fail(SolveStatus::kInvalidInput, StopReason::kInvalidInput, invalid);

  PlanningProblem problem = problem_in;
  std::optional<ReferenceDistanceGrid> grid;
  UseReferenceGrid(config_, guess, &problem, &grid);

  Objective objective(problem, config_, guess.durations_s);
  if (record_history_) objective.RecordInto(&stats.history);
  Eigen::VectorXd x = objective.Pack(guess);
  stats.initial = objective.EvaluateAt(x, nullptr);
  if (!std::isfinite(stats.initial.total)) {
    return fail(SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "the initial guess has a non-finite cost");
  }

  double fx = 0;
  bool returned_best_seen = false;  // x is not the last iterate (LBFGSpp threw)
  if (config_.solver.algorithm == SolverAlgorithm::kScipyLbfgsb) {
    ScipyLbfgsbSettings settings;
    settings.memory = config_.solver.memory;
    settings.max_iterations = config_.solver.max_iterations;
    settings.ftol = config_.solver.relative_cost_tolerance;
    settings.pgtol = config_.solver.gradient_tolerance;
    settings.max_line_search = config_.solver.max_line_search;
    settings.scaled_first_step = config_.solver.first_step == FirstStep::kScaled;
    IterateCallback on_iterate;
    if (record_history_) {
      on_iterate = [&objective](double f, const Eigen::VectorXd& g) {
        objective.RecordIterate(f, g);
      };
    }
    const ScipyLbfgsbResult run = MinimizeScipyLbfgsb(
        [&objective](const Eigen::VectorXd& at, Eigen::VectorXd& grad) {
          return objective(at, grad);
        },
        settings, &x, &fx, on_iterate);
    stats.iterations = run.iterations;
    stats.stop_reason = run.reason;
    stats.message = run.message;
    stats.status = run.reason == StopReason::kLineSearchFailed ? SolveStatus::kLineSearchFailed
                   : run.reason == StopReason::kMaxIterations  ? SolveStatus::kMaxIterations
                                                               : SolveStatus::kConverged;
    if (run.reason == StopReason::kNonFinite) {
      return fail(SolveStatus::kNonFiniteCost, StopReason::kNonFinite, run.message);
    }
  } else {
    try {
      if (x.size() > 0) {
        stats.iterations = RunConfiguredLbfgs(config_.solver, objective, x, fx);
      }
      stats.status = SolveStatus::kConverged;
    } catch (const std::exception& e) {
      // LBFGSpp may leave x at a rejected trial point: take the best iterate seen instead.
      stats.status = SolveStatus::kLineSearchFailed;
      stats.stop_reason = StopReason::kLineSearchFailed;
      stats.message = e.what();
      stats.iterations = std::max(0, objective.improvements() - 1);
      x = objective.best_x();
      returned_best_seen = true;
    }
  }
  stats.evaluations = objective.evaluations();
  stats.non_finite_evaluations = objective.non_finite_evaluations();
  stats.initial_gradient_norm = objective.initial_gradient_norm();
  stats.first_line_search_evaluations = objective.first_line_search_evaluations();
  if (objective.best_x().size() != x.size()) {  // no finite evaluation at all
    return fail(SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "every evaluation of the cost or its gradient was non-finite");
  }

  Eigen::VectorXd grad;
  stats.final = objective.EvaluateAt(x, &grad);
  if (!std::isfinite(stats.final.total) || !grad.allFinite()) {
    return fail(SolveStatus::kNonFiniteCost, StopReason::kNonFinite,
                "the final cost or its gradient is non-finite");
  }
  // The history ends at the returned point (also for an empty x, which is never evaluated).
  if (returned_best_seen || (record_history_ && stats.history.empty())) {
    objective.RecordIterate(stats.final.total, grad);
  }
  if (config_.solver.algorithm == SolverAlgorithm::kLbfgspp &&
      stats.status == SolveStatus::kConverged) {
    stats.stop_reason = LbfgsppStopReason(config_.solver, stats.iterations, grad.norm());
    if (stats.stop_reason == StopReason::kMaxIterations) stats.status = SolveStatus::kMaxIterations;
  }
  result.solution = objective.Unpack(x);
  result.trajectory = MakeTrajectory(problem, result.solution);
  return finish();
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

struct PackedObjective::Impl {
  OptimizerConfig config;
  PlanningProblem problem;
  std::optional<ReferenceDistanceGrid> grid;
  std::optional<Objective> objective;
  Eigen::VectorXd x0;
};

PackedObjective::PackedObjective(const OptimizerConfig& config, const PlanningProblem& problem,
                                 const InitialGuess& guess_in)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->problem = problem;
  InitialGuess guess = guess_in;
  int clamped = 0;
  const std::string invalid = PrepareGuess(problem, config, &guess, &clamped);
  if (!invalid.empty()) throw std::invalid_argument(invalid);
  UseReferenceGrid(config, guess, &impl_->problem, &impl_->grid);
  impl_->objective.emplace(impl_->problem, impl_->config, guess.durations_s);
  impl_->x0 = impl_->objective->Pack(guess);
}

PackedObjective::~PackedObjective() = default;

const Eigen::VectorXd& PackedObjective::x0() const { return impl_->x0; }

double PackedObjective::operator()(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  return (*impl_->objective)(x, *gradient);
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
