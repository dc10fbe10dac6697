#pragma once

// The Planner: an initializer, the optimizer, the paper's retry protocol and the fallback to the
// uniform guess, for one replanning problem.

#include <memory>
#include <string>
#include <vector>

#include "common/config_archive.h"
#include "optimizer/optimizer.h"
#include "planning/initializer.h"

namespace warmstart {

// The reference planner's retry protocol (the paper's `warm_start_plan` / `plan_once`): after a
// solve whose weighted collision cost w_o * obstacle exceeds `collision_cost_tol`, solve again
// from the uniform guess with every intermediate waypoint coordinate perturbed by
// N(0, sigma_m^2), until the cost is within the tolerance or `attempts` solves were made. The
// attempt with the lowest weighted collision cost is kept (the first of equals). Perturbations
// come from a stream seeded by the observation's seed, so a replan is repeatable.
struct RetryPolicy {
  bool enabled = false;            // off: one solve per replan
  int attempts = 5;                // most solves per replan, the first one included (>= 1)
  double sigma_m = 0.5;            // standard deviation of each waypoint coordinate's offset
  double collision_cost_tol = 10;  // retry while w_o * obstacle is above this

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("attempts", &attempts, AtLeast{1});
    a->Visit("sigma_m", &sigma_m, NonNegative());
    a->Visit("collision_cost_tol", &collision_cost_tol, NonNegative());
  }
};

// The protocol as the reference's simulation runs used it: launch/config/planner_config.yaml,
// which planner.launch loads into the planner node, sets collision_cost_tol 5; 10 is only the
// nodes' and expert_planner.py's fallback default (this project's "paper" mode).
// Inline: the config readers (and the flight-config fuzzer, which links no planner) use it.
inline RetryPolicy ReferenceRetryPolicy() {
  RetryPolicy policy;
  policy.enabled = true;
  policy.collision_cost_tol = 5;
  return policy;
}

// What each solve of a replan did.
struct AttemptStats {
  int iterations = 0;         // the attempt's chosen candidate
  int total_iterations = 0;   // every candidate of the attempt
  int evaluations = 0;        // every candidate of the attempt
  double collision_cost = 0;  // w_o * obstacle of the chosen candidate; +inf without one
  std::string stop_reason;    // the chosen candidate's (optimizer::StopReason), else the first's
};

// A planner is an initializer plus the one shared optimizer: every candidate the initializer
// returns is optimized and the cheapest optimum wins, inside the retry protocol when it is on.
// When the initializer fails (no path, timeout, no candidates) the planner falls back to the
// uniform guess and records it.
struct PlanResult {
  InitResult init;                         // what the initializer returned
  bool used_fallback = false;              // the uniform guess replaced a failed initializer
  std::vector<InitialGuess> guesses;       // what was optimized (or returned, when not optimizing)
  optimizer::OptimizeResult optimization;  // the kept attempt's; empty when not optimizing
  std::vector<AttemptStats> attempts;      // every solve, in order; empty when not optimizing
  int kept_attempt = 0;                    // index into `attempts` of `optimization`
  Trajectory trajectory;                   // the chosen trajectory; empty on failure
  bool ok = false;
  double init_wall_ms = 0, init_cpu_ms = 0;
  double opt_wall_ms = 0, opt_cpu_ms = 0;
  double total_wall_ms = 0, total_cpu_ms = 0;

  // Summed over the attempts: the paper's iteration count (each attempt's chosen candidate),
  // every candidate's iterations (for the multistart expert: all starts), cost evaluations.
  int Iterations() const;
  int TotalIterations() const;
  int Evaluations() const;
  // The kept attempt's stop reason (its chosen candidate's, else its first's); "" when nothing
  // was optimized.
  std::string KeptStopReason() const;
};

class Planner {
 public:
  // `optimize` false returns the initializer's first candidate as the trajectory (NN-only).
  Planner(std::string name, std::unique_ptr<Initializer> initializer,
          optimizer::MincoOptimizer optimizer, bool optimize = true, RetryPolicy retry = {});

  PlanResult Plan(const Observation& obs, const Deadline& init_deadline) const;
  const std::string& name() const { return name_; }
  // Whether planning reads the observation's depth image (the uniform fallback does not).
  bool ReadsDepth() const { return initializer_->ReadsDepth(); }
  const optimizer::MincoOptimizer& optimizer() const { return optimizer_; }
  const RetryPolicy& retry() const { return retry_; }

 private:
  std::string name_;
  std::unique_ptr<Initializer> initializer_;
  optimizer::MincoOptimizer optimizer_;
  bool optimize_;
  RetryPolicy retry_;
};

// The perturbed uniform guess of retry attempt `attempt` (>= 1): deterministic in
// (obs.seed, attempt).
InitialGuess PerturbedUniformGuess(const Observation& obs, double sigma_m, int attempt);

// The optimizer's view of an observation.
optimizer::PlanningProblem ProblemFromObservation(const Observation& obs);
// Fills the optimizer-owned fields of an observation (M, D, speed limit, time bounds).
void ApplyOptimizerSettings(const optimizer::OptimizerConfig& config, Observation* obs);

}  // namespace warmstart
