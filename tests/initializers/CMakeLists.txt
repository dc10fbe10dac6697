set(init_test_libs warmstart_initializers GTest::gmock)
warmstart_add_test(registry_test registry_test.cc LIBS ${init_test_libs})
warmstart_add_test(initializer_contract_test initializer_contract_test.cc LIBS ${init_test_libs})
if(TARGET warmstart_learning_torch)
  target_link_libraries(initializer_contract_test PRIVATE warmstart_learning_torch)
  target_compile_definitions(initializer_contract_test PRIVATE WARMSTART_TEST_HAVE_TORCH=1)
  warmstart_add_test(neural_initializer_test neural_initializer_test.cc
                     LIBS ${init_test_libs} warmstart_learning_torch)
endif()
warmstart_add_test(astar_initializer_test astar_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(multistart_initializer_test multistart_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(previous_initializer_test previous_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(planner_test planner_test.cc LIBS ${init_test_libs})

# Two plugin libraries for the registry test: one that registers, one without the entry point.
add_library(test_good_plugin MODULE test_good_plugin.cc)
target_link_libraries(test_good_plugin PRIVATE warmstart_initializers)
add_library(test_bad_plugin MODULE test_bad_plugin.cc)
add_dependencies(registry_test test_good_plugin test_bad_plugin)
target_compile_definitions(registry_test PRIVATE
  GOOD_PLUGIN_PATH="$<TARGET_FILE:test_good_plugin>"
  BAD_PLUGIN_PATH="$<TARGET_FILE:test_bad_plugin>")
warmstart_add_test(ompl_initializer_test ompl_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(uniform_initializer_test uniform_initializer_test.cc LIBS ${init_test_libs})
