#include "initializers/planner.h"

#include <chrono>

#include "common/cpu_time.h"
#include "initializers/uniform_initializer.h"

namespace warmstart {
namespace {

double WallMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

optimizer::PlanningProblem ProblemFromObservation(const Observation& obs) {
  optimizer::PlanningProblem problem;
  problem.start = obs.start;
  problem.target = obs.target;
  problem.piece_count = obs.piece_count;
  problem.dimension = obs.dimension;
  problem.map = obs.map;
  return problem;
}

void ApplyOptimizerSettings(const optimizer::OptimizerConfig& config, Observation* obs) {
  obs->max_speed_mps = config.cost.max_speed_mps;
  obs->min_piece_duration_s = config.time_map.min_s;
  obs->max_piece_duration_s = config.time_map.max_s;
}

Planner::Planner(std::string name, std::unique_ptr<Initializer> initializer,
                 optimizer::MincoOptimizer optimizer, bool optimize)
    : name_(std::move(name)),
      initializer_(std::move(initializer)),
      optimizer_(std::move(optimizer)),
      optimize_(optimize) {}

PlanResult Planner::Plan(const Observation& obs, const Deadline& init_deadline) const {
  PlanResult result;
  const double wall0 = WallMs(), cpu0 = ThreadCpuMs();
  try {
    result.init = initializer_->Initialize(obs, init_deadline);
  } catch (const std::exception& e) {
    result.init.status = InitStatus::kFailed;
    result.init.message = e.what();
  }
  result.guesses = result.init.candidates;
  if (result.init.status != InitStatus::kOk || result.guesses.empty()) {
    result.used_fallback = true;
    result.guesses = {UniformInitializer().Guess(obs)};
  }
  const double wall1 = WallMs(), cpu1 = ThreadCpuMs();
  result.init_time_ms = wall1 - wall0;
  result.init_cpu_ms = cpu1 - cpu0;

  const optimizer::PlanningProblem problem = ProblemFromObservation(obs);
  if (optimize_) {
    result.optimization = optimizer_.Optimize(problem, result.guesses);
    result.ok = result.optimization.ok();
    if (result.ok) result.trajectory = result.optimization.best().trajectory;
  } else {
    const InitialGuess& guess = result.guesses.front();
    result.ok = guess.waypoints.allFinite() && guess.durations_s.allFinite() &&
                (guess.durations_s.array() > 0).all();
    if (result.ok) result.trajectory = optimizer::MakeTrajectory(problem, guess);
  }
  const double wall2 = WallMs(), cpu2 = ThreadCpuMs();
  result.opt_time_ms = wall2 - wall1;
  result.opt_cpu_ms = cpu2 - cpu1;
  result.total_time_ms = wall2 - wall0;
  result.total_cpu_ms = cpu2 - cpu0;
  return result;
}

}  // namespace warmstart
