set(init_test_libs warmstart_initializers GTest::gmock)
# The contract suite runs every registered initializer, the network's included.
warmstart_add_test(initializer_contract_test initializer_contract_test.cc
                   LIBS warmstart_builtin_initializers warmstart_cli GTest::gmock)
if(TARGET warmstart_learning_torch)
  # It writes a tiny model with NeoModel; the registry opens the library itself.
  target_link_libraries(initializer_contract_test PRIVATE warmstart_learning_torch)
  target_compile_definitions(initializer_contract_test PRIVATE WARMSTART_TEST_HAVE_TORCH=1)
endif()
warmstart_add_test(astar_initializer_test astar_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(multistart_initializer_test multistart_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(previous_initializer_test previous_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(ompl_initializer_test ompl_initializer_test.cc LIBS ${init_test_libs})
warmstart_add_test(uniform_initializer_test uniform_initializer_test.cc LIBS ${init_test_libs})
