add_library(warmstart_sweep
  sweep_config.cc
  sweep_runner.cc
  isolated_run.cc
  runs_log.cc
)
target_link_libraries(warmstart_sweep PUBLIC warmstart_common Threads::Threads)

# Flying the runs of a sweep (needs the simulator).
add_library(warmstart_sweep_flights flight_runner.cc solves_runner.cc)
target_link_libraries(warmstart_sweep_flights PUBLIC warmstart_sweep warmstart_sim)
target_compile_definitions(warmstart_sweep PRIVATE
  WARMSTART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WARMSTART_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
