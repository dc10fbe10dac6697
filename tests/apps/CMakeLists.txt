warmstart_add_test(cli_test cli_test.cc LIBS warmstart_common GTest::gmock)
add_dependencies(cli_test warmstart test_good_plugin)
target_compile_definitions(cli_test PRIVATE
  WARMSTART_BINARY="$<TARGET_FILE:warmstart>"
  GOOD_PLUGIN_PATH="$<TARGET_FILE:test_good_plugin>"
  EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
if(TARGET warmstart_learning_torch)
  warmstart_add_test(learning_cli_test learning_cli_test.cc LIBS warmstart_learning GTest::gmock)
  add_dependencies(learning_cli_test warmstart)
  target_compile_definitions(learning_cli_test PRIVATE WARMSTART_BINARY="$<TARGET_FILE:warmstart>")
endif()

# Every command of the README's Usage block, from a clean directory with the shipped example files
# (the long ones cut down, each with its reason), in Debian's Python.
add_test(NAME apps.usage_block
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/usage_block_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/usage-block-work)
set_tests_properties(apps.usage_block PROPERTIES TIMEOUT 1200)

# `solve --history` drawn by scripts/plot_report.py --solves, in Debian's Python (matplotlib).
add_test(NAME apps.solve_history_plot
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/solve_history_plot_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/solve-history-work)
