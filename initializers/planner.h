#pragma once

#include <memory>
#include <string>
#include <vector>

#include "initializers/initializer.h"
#include "optimizer/optimizer.h"

namespace warmstart {

// A planner is an initializer plus the one shared optimizer: every candidate the initializer
// returns is optimized and the cheapest optimum wins. When the initializer fails (no path,
// timeout, no candidates) the planner falls back to the uniform guess and records it.
struct PlanResult {
  InitResult init;                         // what the initializer returned
  bool used_fallback = false;              // the uniform guess replaced a failed initializer
  std::vector<InitialGuess> guesses;       // what was optimized (or returned, when not optimizing)
  optimizer::OptimizeResult optimization;  // empty when the planner does not optimize
  Trajectory trajectory;                   // the chosen trajectory; empty on failure
  bool ok = false;
  double init_time_ms = 0, init_cpu_ms = 0;
  double opt_time_ms = 0, opt_cpu_ms = 0;
  double total_time_ms = 0, total_cpu_ms = 0;
};

class Planner {
 public:
  // `optimize` false returns the initializer's first candidate as the trajectory (NN-only).
  Planner(std::string name, std::unique_ptr<Initializer> initializer,
          optimizer::MincoOptimizer optimizer, bool optimize = true);

  PlanResult Plan(const Observation& obs, const Deadline& init_deadline) const;
  const std::string& name() const { return name_; }
  const optimizer::MincoOptimizer& optimizer() const { return optimizer_; }

 private:
  std::string name_;
  std::unique_ptr<Initializer> initializer_;
  optimizer::MincoOptimizer optimizer_;
  bool optimize_;
};

// The optimizer's view of an observation.
optimizer::PlanningProblem ProblemFromObservation(const Observation& obs);
// Fills the optimizer-owned fields of an observation (M, D, speed limit, time bounds).
void ApplyOptimizerSettings(const optimizer::OptimizerConfig& config, Observation* obs);

}  // namespace warmstart
