set(planning_test_libs warmstart_builtin_initializers GTest::gmock)
warmstart_add_test(registry_test registry_test.cc LIBS ${planning_test_libs})
warmstart_add_test(planner_test planner_test.cc LIBS ${planning_test_libs})

# Two plugin libraries for the registry test: one that registers, one without the entry point.
add_library(test_good_plugin MODULE test_good_plugin.cc)
target_link_libraries(test_good_plugin PRIVATE warmstart_initializers)
add_library(test_bad_plugin MODULE test_bad_plugin.cc)
add_dependencies(registry_test test_good_plugin test_bad_plugin)
target_compile_definitions(registry_test PRIVATE
  GOOD_PLUGIN_PATH="$<TARGET_FILE:test_good_plugin>"
  BAD_PLUGIN_PATH="$<TARGET_FILE:test_bad_plugin>")
