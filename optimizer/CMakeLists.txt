add_library(warmstart_optimizer
  banded_system.cc
  config_json.cc
  cost.cc
  minco.cc
  optimizer.cc
  reference_grid.cc
  scipy_lbfgsb.cc
)
target_link_libraries(warmstart_optimizer PUBLIC warmstart_common)
