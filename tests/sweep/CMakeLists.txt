warmstart_add_test(sweep_config_test sweep_config_test.cc LIBS warmstart_sweep GTest::gmock)
target_compile_definitions(sweep_config_test PRIVATE
  WARMSTART_SOURCE_DIR_FOR_TESTS="${PROJECT_SOURCE_DIR}")
warmstart_add_test(sweep_runner_test sweep_runner_test.cc LIBS warmstart_sweep GTest::gmock)
warmstart_add_test(sweep_cli_test sweep_cli_test.cc LIBS warmstart_sweep_flights)
add_dependencies(sweep_cli_test warmstart)
target_compile_definitions(sweep_cli_test PRIVATE WARMSTART_BINARY="$<TARGET_FILE:warmstart>")
warmstart_add_test(flight_runner_test flight_runner_test.cc LIBS warmstart_sweep_flights
  warmstart_builtin_initializers GTest::gmock)

# Deliberately broken initializers: a misbehaving plugin never takes a sweep down.
add_library(test_broken_plugin MODULE test_broken_plugin.cc)
target_link_libraries(test_broken_plugin PRIVATE warmstart_initializers)
add_dependencies(sweep_cli_test test_broken_plugin)
target_compile_definitions(sweep_cli_test PRIVATE
  BROKEN_PLUGIN_PATH="$<TARGET_FILE:test_broken_plugin>")
if(WARMSTART_SANITIZE)
  target_compile_definitions(sweep_cli_test PRIVATE WARMSTART_SANITIZED=1)
endif()
if(WARMSTART_TSAN)
  target_compile_definitions(sweep_cli_test PRIVATE WARMSTART_THREAD_SANITIZED=1)
endif()
