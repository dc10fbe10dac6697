#pragma once

// The spatial-temporal optimizer every initializer feeds (MincoOptimizer): its configuration
// (cost, time bounds, L-BFGS settings, presets), the planning problem, and the results and stats of
// a solve.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/config_archive.h"
#include "common/initial_guess.h"
#include "common/map_view.h"
#include "common/state.h"
#include "common/trajectory.h"
#include "optimizer/cost.h"
#include "optimizer/stop_reason.h"
#include "optimizer/time_map.h"

namespace warmstart::optimizer {

enum class LineSearchKind {
  kBracketing,          // bracketing to the weak Wolfe conditions (default: fewest evaluations
                        // and no failures on the piecewise-smooth obstacle costs we tried)
  kBacktrackingArmijo,  // sufficient decrease only
  kBacktrackingWolfe,   // backtracking / expansion until the weak Wolfe conditions hold
  kNocedalWright,       // strong Wolfe conditions, Nocedal & Wright's zoom
};

// Which L-BFGS runs the solve.
enum class SolverAlgorithm {
  kLbfgspp,      // "lbfgspp": LBFGSpp's LBFGSSolver with `line_search`; termination on the
                 // gradient's 2-norm <= gradient_tolerance, or a relative cost decrease
                 // <= relative_cost_tolerance over `past` iterations, or max_iterations
  kScipyLbfgsb,  // "scipy_lbfgsb": SciPy's L-BFGS-B without bounds (optimizer/scipy_lbfgsb.h),
                 // the reference implementation's solver; termination on the gradient's
                 // infinity norm <= gradient_tolerance (pgtol) or a one-iteration relative
                 // reduction <= relative_cost_tolerance (ftol); `past` and `line_search` unused
};
// The first trial step of every line search after the first (the first one always tries a
// step of length 1 along -grad).
enum class FirstStep {
  kUnit,    // "unit": 1, the quasi-Newton step
  kScaled,  // "scaled": the previous accepted step times g_{k-1}.d_{k-1} / g_k.d_k (Nocedal &
            // Wright, eq. 3.60)
};

// L-BFGS settings. See SolverAlgorithm for the termination tests of each algorithm.
struct SolverConfig {
  SolverAlgorithm algorithm = SolverAlgorithm::kLbfgspp;
  FirstStep first_step = FirstStep::kUnit;
  int max_iterations = 200;
  double gradient_tolerance = 1e-4;       // absolute, on the gradient norm
  double relative_cost_tolerance = 1e-4;  // LBFGSpp `delta`, relative to max(|K|, 1)
  int past = 3;                           // LBFGSpp `past`; 0 disables the cost test
  int memory = 8;                         // correction pairs kept
  int max_line_search = 64;               // trials per line search
  LineSearchKind line_search = LineSearchKind::kBracketing;
};

const EnumNames<LineSearchKind>& LineSearchKindNames();
const EnumNames<PenaltyKind>& PenaltyKindNames();
const EnumNames<SolverAlgorithm>& SolverAlgorithmNames();
const EnumNames<FirstStep>& FirstStepNames();
const EnumNames<SampleRule>& SampleRuleNames();
const EnumNames<DistanceSource>& DistanceSourceNames();
const EnumNames<TimeGradient>& TimeGradientNames();

// Named bundles of settings: "optimizer": {"preset": "reference"} sets every field the preset
// names, and keys given next to "preset" override it.
enum class OptimizerPreset {
  kDefault,    // "default": this project's solver (the struct defaults)
  kReference,  // "reference": the numerics of the paper's public reference implementation
               // (Amos-Chen98/neo-planner, expert_planner.py + esdf.py): SciPy L-BFGS-B with
               // tol 1e-4, maxcor 10, maxls 20, maxiter 15000; samples every 0.1 s with end
               // weights 0.5; the unsigned nearest-cell distance grid with unscaled central
               // differences; the reference's time gradient (docs/solver.md)
};
const EnumNames<OptimizerPreset>& OptimizerPresetNames();

struct OptimizerConfig;
// Sets every field `preset` covers (the cost weights, bounds and limits are not among them: both
// solvers use the paper's).
void ApplyPreset(OptimizerPreset preset, OptimizerConfig* config);

struct OptimizerConfig {
  OptimizerPreset preset = OptimizerPreset::kDefault;  // provenance: the last preset applied
  CostConfig cost;
  TimeMap time_map;                 // piece duration bounds (paper: 0.5 .. 5.0 s)
  SolverConfig solver;
  bool optimize_durations = true;   // false: spatial-only, durations held at the guess

  // One flat object: CostConfig's and SolverConfig's field names, min_piece_duration_s and
  // max_piece_duration_s (TimeMap), optimize_durations (common/config_archive.h).
  template <class Archive>
  void Serialize(Archive* a) {
    // The preset first, so that the keys beside it override it. Written only when it is not
    // the default, so that configs (and run keys) from before presets are unchanged.
    if constexpr (Archive::kReading) {
      if (a->Has("preset")) {
        a->Visit("preset", &preset, OptimizerPresetNames());
        ApplyPreset(preset, this);
      }
    } else if (preset != OptimizerPreset::kDefault) {
      a->Visit("preset", &preset, OptimizerPresetNames());
    }
    a->Visit("weight_effort", &cost.weight_effort, NonNegative());
    a->Visit("weight_time", &cost.weight_time, NonNegative());
    a->Visit("weight_obstacle", &cost.weight_obstacle, NonNegative());
    a->Visit("weight_dynamics", &cost.weight_dynamics, NonNegative());
    a->Visit("safe_distance_m", &cost.safe_distance_m, NonNegative());
    a->Visit("max_speed_mps", &cost.max_speed_mps, Positive());
    a->Visit("max_acceleration_mps2", &cost.max_acceleration_mps2, NonNegative());
    a->Visit("samples_per_piece", &cost.samples_per_piece, AtLeast{1});
    a->Visit("penalty", &cost.penalty, PenaltyKindNames());
    a->Visit("smoothing", &cost.smoothing, Positive());
    // The reference's numerics, each its own option; written only when not the default, so that
    // configs (and run keys) from before them are unchanged, and always under a preset (a key set
    // back to the default beside a preset must read back as written).
    VisitUnlessDefault(a, "sampling", &cost.sampling, SampleRule::kTrapezoid, SampleRuleNames());
    VisitUnlessDefault(a, "sample_step_s", &cost.sample_step_s, 0.1, Positive());
    VisitUnlessDefault(a, "distance", &cost.distance, DistanceSource::kMap, DistanceSourceNames());
    VisitUnlessDefault(a, "distance_grid_resolution_m", &cost.distance_grid_resolution_m, 0.1,
                       Positive());
    VisitUnlessDefault(a, "time_gradient", &cost.time_gradient, TimeGradient::kExact,
                       TimeGradientNames());
    a->Visit("min_piece_duration_s", &time_map.min_s, Positive());
    a->Visit("max_piece_duration_s", &time_map.max_s, Positive());
    if (Archive::kReading) {
      a->Check(time_map.max_s > time_map.min_s, "max_piece_duration_s",
               "a number > min_piece_duration_s (" + std::to_string(time_map.min_s) + ")",
               time_map.max_s);
    }
    VisitUnlessDefault(a, "algorithm", &solver.algorithm, SolverAlgorithm::kLbfgspp,
                       SolverAlgorithmNames());
    VisitUnlessDefault(a, "first_step", &solver.first_step, FirstStep::kUnit, FirstStepNames());
    a->Visit("max_iterations", &solver.max_iterations, AtLeast{1});
    a->Visit("gradient_tolerance", &solver.gradient_tolerance, Positive());
    a->Visit("relative_cost_tolerance", &solver.relative_cost_tolerance, NonNegative());
    a->Visit("past", &solver.past, AtLeast{0});
    a->Visit("memory", &solver.memory, AtLeast{1});
    a->Visit("max_line_search", &solver.max_line_search, AtLeast{1});
    a->Visit("line_search", &solver.line_search, LineSearchKindNames());
    a->Visit("optimize_durations", &optimize_durations);
  }

 private:
  template <class Archive, class T, class... Rule>
  void VisitUnlessDefault(Archive* a, const char* key, T* value, const T& default_value,
                          const Rule&... rule) {
    warmstart::VisitUnlessDefault(a, preset != OptimizerPreset::kDefault, key, value,
                                  default_value, rule...);
  }
};

// One planning instance. For dimension 2 the trajectory lies in the plane z = start altitude.
struct PlanningProblem {
  State start;
  State target;
  int piece_count = 3;     // M
  int dimension = 2;       // D, 2 or 3
  const MapView* map = nullptr;
};

enum class SolveStatus {
  kConverged,          // gradient or relative cost test met
  kMaxIterations,      // stopped at the iteration limit
  kLineSearchFailed,   // LBFGSpp threw; the best iterate seen is returned
  kInvalidInput,       // a guess of the wrong shape or with non-finite values
  kNonFiniteCost,      // the cost or its gradient became NaN/inf; no trajectory returned
};
const char* ToString(SolveStatus status);

const char* ToString(LineSearchKind kind);

// One solve's iterates: the cost and the cost gradient's 2-norm at the guess (entry 0), after
// every accepted step (an iteration), and, after an LBFGSpp line search failure, at the point the
// solve returns (the best one seen). The last entry is the returned point's: its cost is
// SolveStats::final.total. Recorded only under MincoOptimizer::RecordHistory (docs/solver.md).
struct IterationHistory {
  std::vector<double> cost;
  std::vector<double> gradient_norm;  // 2-norm for both algorithms (scipy_lbfgsb's test: max)
  bool empty() const { return cost.empty(); }
};

struct SolveStats {
  SolveStatus status = SolveStatus::kInvalidInput;
  StopReason stop_reason = StopReason::kInvalidInput;
  std::string message;
  int iterations = 0;    // L-BFGS iterations (scipy_lbfgsb: accepted steps, as SciPy's `nit`)
  int evaluations = 0;   // cost + gradient evaluations
  double wall_ms = 0;
  double cpu_ms = 0;  // thread CPU time
  int clamped_durations = 0;  // guess durations moved inside the open time bounds
  int non_finite_evaluations = 0;  // trial points whose cost read as +inf
  double initial_gradient_norm = 0;       // |grad K| at the guess (L-BFGS's first trial step is
                                          // along -grad, of length 1 / |grad K| times |grad K| = 1)
  int first_line_search_evaluations = 0;  // trial points of the first line search
  CostTerms initial;
  CostTerms final;
  IterationHistory history;  // empty unless the optimizer records it
  bool ok() const {
    return status == SolveStatus::kConverged || status == SolveStatus::kMaxIterations ||
           status == SolveStatus::kLineSearchFailed;
  }
};

struct CandidateResult {
  SolveStats stats;
  InitialGuess solution;  // optimized waypoints and durations
  Trajectory trajectory;  // 3D world-frame trajectory of the solution
};

struct OptimizeResult {
  int best_index = -1;  // into candidates; -1 when no candidate produced a trajectory
  std::vector<CandidateResult> candidates;
  double wall_ms = 0;  // all candidates together
  double cpu_ms = 0;
  bool ok() const { return best_index >= 0; }
  const CandidateResult& best() const { return candidates.at(best_index); }
};

// The one spatial-temporal optimizer every initializer feeds.
class MincoOptimizer {
 public:
  explicit MincoOptimizer(OptimizerConfig config) : config_(std::move(config)) {}

  // Optimizes one guess.
  CandidateResult Solve(const PlanningProblem& problem, const InitialGuess& guess) const;
  // Optimizes every guess and keeps the cheapest successful one.
  OptimizeResult Optimize(const PlanningProblem& problem,
                          const std::vector<InitialGuess>& guesses) const;
  // Cost of a guess without optimizing it (durations clamped as in Solve).
  CostTerms Evaluate(const PlanningProblem& problem, const InitialGuess& guess) const;

  const OptimizerConfig& config() const { return config_; }
  // Whether every solve fills SolveStats::history (off: nothing is recorded). The results are
  // the same either way.
  void RecordHistory(bool on) { record_history_ = on; }
  bool records_history() const { return record_history_; }

 private:
  OptimizerConfig config_;
  bool record_history_ = false;
};

// Builds the 3D trajectory of a solution (D = 2: z fixed at altitude_m).
Trajectory MakeTrajectory(const PlanningProblem& problem, const InitialGuess& solution);

}  // namespace warmstart::optimizer
