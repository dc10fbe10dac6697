#include "planning/planner.h"

#include <chrono>
#include <limits>
#include <random>

#include "common/cpu_time.h"
#include "common/error.h"
#include "common/random.h"
#include "planning/guess_shapes.h"

namespace warmstart {
namespace {

AttemptStats Summarize(const optimizer::OptimizeResult& result, double weight_obstacle) {
  AttemptStats a;
  for (const auto& candidate : result.candidates) {
    a.total_iterations += candidate.stats.iterations;
    a.evaluations += candidate.stats.evaluations;
  }
  if (result.ok()) {
    a.iterations = result.best().stats.iterations;
    a.collision_cost = weight_obstacle * result.best().stats.final.obstacle;
    a.stop_reason = optimizer::ToString(result.best().stats.stop_reason);
  } else {
    a.collision_cost = std::numeric_limits<double>::infinity();
    if (!result.candidates.empty()) {
      a.stop_reason = optimizer::ToString(result.candidates.front().stats.stop_reason);
    }
  }
  return a;
}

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

std::string PlanResult::KeptStopReason() const {
  return attempts.empty() ? std::string() : attempts[kept_attempt].stop_reason;
}

int PlanResult::Iterations() const {
  int n = 0;
  for (const auto& a : attempts) n += a.iterations;
  return n;
}

int PlanResult::TotalIterations() const {
  int n = 0;
  for (const auto& a : attempts) n += a.total_iterations;
  return n;
}

int PlanResult::Evaluations() const {
  int n = 0;
  for (const auto& a : attempts) n += a.evaluations;
  return n;
}

InitialGuess PerturbedUniformGuess(const Observation& obs, double sigma_m, int attempt) {
  InitialGuess guess = UniformGuess(obs);
  std::mt19937_64 rng(
      SplitMix64(SplitMix64(obs.seed ^ 0x7265747279ull) ^ static_cast<uint64_t>(attempt)));
  for (Eigen::Index j = 0; j < guess.waypoints.cols(); ++j) {
    for (Eigen::Index i = 0; i < guess.waypoints.rows(); ++i) {
      guess.waypoints(i, j) += sigma_m * StandardNormal(rng);
    }
  }
  return guess;
}

Planner::Planner(std::string name, std::unique_ptr<Initializer> initializer,
                 optimizer::MincoOptimizer optimizer, bool optimize, RetryPolicy retry)
    : name_(std::move(name)),
      initializer_(std::move(initializer)),
      optimizer_(std::move(optimizer)),
      optimize_(optimize),
      retry_(retry) {
  if (retry_.enabled &&
      (retry_.attempts < 1 || !(retry_.sigma_m >= 0) || !(retry_.collision_cost_tol >= 0))) {
    throw InputError("retry: expected attempts >= 1, sigma_m >= 0 and collision_cost_tol >= 0");
  }
}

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
    result.guesses = {UniformGuess(obs)};
  }
  const double wall1 = WallMs(), cpu1 = ThreadCpuMs();
  result.init_wall_ms = wall1 - wall0;
  result.init_cpu_ms = cpu1 - cpu0;

  const optimizer::PlanningProblem problem = ProblemFromObservation(obs);
  if (optimize_) {
    const double w_o = optimizer_.config().cost.weight_obstacle;
    result.optimization = optimizer_.Optimize(problem, result.guesses);
    result.attempts.push_back(Summarize(result.optimization, w_o));
    const int attempts = retry_.enabled ? retry_.attempts : 1;
    for (int attempt = 1; attempt < attempts; ++attempt) {
      if (result.attempts[result.kept_attempt].collision_cost <= retry_.collision_cost_tol) break;
      optimizer::OptimizeResult again =
          optimizer_.Optimize(problem, {PerturbedUniformGuess(obs, retry_.sigma_m, attempt)});
      result.attempts.push_back(Summarize(again, w_o));
      if (result.attempts.back().collision_cost <
          result.attempts[result.kept_attempt].collision_cost) {
        result.kept_attempt = attempt;
        result.optimization = std::move(again);
      }
    }
    result.ok = result.optimization.ok();
    if (result.ok) result.trajectory = result.optimization.best().trajectory;
  } else {
    const InitialGuess& guess = result.guesses.front();
    const bool sized = guess.waypoints.rows() == obs.dimension &&
                       guess.waypoints.cols() == obs.piece_count - 1 &&
                       guess.durations_s.size() == obs.piece_count;
    result.ok = sized && guess.waypoints.allFinite() && guess.durations_s.allFinite() &&
                (guess.durations_s.array() > 0).all();
    if (result.ok) result.trajectory = optimizer::MakeTrajectory(problem, guess);
  }
  const double wall2 = WallMs(), cpu2 = ThreadCpuMs();
  result.opt_wall_ms = wall2 - wall1;
  result.opt_cpu_ms = cpu2 - cpu1;
  result.total_wall_ms = wall2 - wall0;
  result.total_cpu_ms = cpu2 - cpu0;
  return result;
}

}  // namespace warmstart
