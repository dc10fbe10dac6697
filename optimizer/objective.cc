#include "optimizer/objective.h"

#include <algorithm>
#include <string>

namespace warmstart::optimizer {

Eigen::MatrixXd BoundaryMatrix(const State& state, int dimension) {
  Eigen::MatrixXd m(dimension, 3);
  m.col(0) = state.position.head(dimension);
  m.col(1) = state.velocity.head(dimension);
  m.col(2) = state.acceleration.head(dimension);
  return m;
}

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

}  // namespace

void UseReferenceGrid(const OptimizerConfig& config, const InitialGuess& guess,
                      PlanningProblem* problem, std::optional<ReferenceDistanceGrid>* grid) {
  if (config.cost.distance != DistanceSource::kReferenceGrid || problem->map == nullptr) return;
  grid->emplace(*problem->map, config.cost.distance_grid_resolution_m,
                problem->start.position.z(), ReferenceGridWindow(*problem, guess));
  problem->map = &**grid;
}

}  // namespace warmstart::optimizer
