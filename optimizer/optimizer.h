#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/config_archive.h"
#include "common/initial_guess.h"
#include "common/map_view.h"
#include "common/state.h"
#include "common/trajectory.h"
#include "optimizer/cost.h"
#include "optimizer/time_map.h"

namespace warmstart::optimizer {

enum class LineSearchKind {
  kBracketing,          // bracketing to the weak Wolfe conditions (default: fewest evaluations
                        // and no failures on the piecewise-smooth obstacle costs we tried)
  kBacktrackingArmijo,  // sufficient decrease only
  kBacktrackingWolfe,   // backtracking / expansion until the weak Wolfe conditions hold
  kNocedalWright,       // strong Wolfe conditions, Nocedal & Wright's zoom
};

// L-BFGS settings (LBFGSpp). Termination: gradient norm <= gradient_tolerance, or a relative
// cost decrease <= relative_cost_tolerance over `past` iterations, or max_iterations.
struct SolverConfig {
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

struct OptimizerConfig {
  CostConfig cost;
  TimeMap time_map;                 // piece duration bounds (paper: 0.5 .. 5.0 s)
  SolverConfig solver;
  bool optimize_durations = true;   // false: spatial-only, durations held at the guess

  // One flat object: CostConfig's and SolverConfig's field names, min_piece_duration_s and
  // max_piece_duration_s (TimeMap), optimize_durations (common/config_archive.h).
  template <class Archive>
  void Serialize(Archive* a) {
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
    a->Visit("min_piece_duration_s", &time_map.min_s, Positive());
    a->Visit("max_piece_duration_s", &time_map.max_s, Positive());
    if (Archive::kReading) {
      a->Check(time_map.max_s > time_map.min_s, "max_piece_duration_s",
               "a number > min_piece_duration_s (" + std::to_string(time_map.min_s) + ")",
               time_map.max_s);
    }
    a->Visit("max_iterations", &solver.max_iterations, AtLeast{1});
    a->Visit("gradient_tolerance", &solver.gradient_tolerance, Positive());
    a->Visit("relative_cost_tolerance", &solver.relative_cost_tolerance, NonNegative());
    a->Visit("past", &solver.past, AtLeast{0});
    a->Visit("memory", &solver.memory, AtLeast{1});
    a->Visit("max_line_search", &solver.max_line_search, AtLeast{1});
    a->Visit("line_search", &solver.line_search, LineSearchKindNames());
    a->Visit("optimize_durations", &optimize_durations);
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

struct SolveStats {
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string message;
  int iterations = 0;    // L-BFGS iterations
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

 private:
  OptimizerConfig config_;
};

// Builds the 3D trajectory of a solution (D = 2: z fixed at altitude_m).
Trajectory MakeTrajectory(const PlanningProblem& problem, const InitialGuess& solution);

}  // namespace warmstart::optimizer
