#include "optimizer/packed_objective.h"

#include <optional>
#include <stdexcept>

#include "optimizer/objective.h"

namespace warmstart::optimizer {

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

}  // namespace warmstart::optimizer
