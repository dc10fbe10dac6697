add_library(warmstart_sweep
  sweep_config.cc
  sweep_runner.cc
)
target_link_libraries(warmstart_sweep PUBLIC warmstart_common Threads::Threads)
target_compile_definitions(warmstart_sweep PRIVATE
  WARMSTART_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  WARMSTART_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
