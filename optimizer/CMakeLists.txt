add_library(warmstart_optimizer
  banded_system.cc
  config_json.cc
  cost.cc
  lbfgs_runs.cc
  minco.cc
  objective.cc
  optimizer.cc
  option_names.cc
  packed_objective.cc
  presets.cc
  reference_grid.cc
  scipy_lbfgsb.cc
)
target_link_libraries(warmstart_optimizer PUBLIC warmstart_common)
