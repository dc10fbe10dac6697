add_library(warmstart_sim
  controller.cc
  dryden_wind.cc
  flight.cc
  flight_config.cc
  flight_metrics.cc
  flight_record.cc
  flight_svg.cc
  flight_vehicle.cc
  iris_plant.cc
  local_target.cc
  plan_verdict.cc
  px4_cascade.cc
  quadrotor.cc
  reference_buffer.cc
  replan_record.cc
  state_estimator.cc
)
target_include_directories(warmstart_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(warmstart_sim PUBLIC warmstart_planning warmstart_optimizer
                      warmstart_mapping warmstart_sensors warmstart_worlds warmstart_common)
