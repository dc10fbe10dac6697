// The optimizer presets: the fields "preset": "default" and "preset": "reference" set.
#include "optimizer/optimizer.h"

namespace warmstart::optimizer {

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

}  // namespace warmstart::optimizer
