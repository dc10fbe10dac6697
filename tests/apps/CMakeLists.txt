warmstart_add_test(cli_test cli_test.cc LIBS warmstart_common GTest::gmock)
add_dependencies(cli_test warmstart test_good_plugin)
target_compile_definitions(cli_test PRIVATE
  WARMSTART_BINARY="$<TARGET_FILE:warmstart>"
  GOOD_PLUGIN_PATH="$<TARGET_FILE:test_good_plugin>"
  EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
