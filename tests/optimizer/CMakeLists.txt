set(optimizer_test_libs warmstart_optimizer GTest::gmock)
warmstart_add_test(banded_system_test banded_system_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(minco_test minco_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(cost_test cost_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(optimizer_test optimizer_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(config_json_test config_json_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(scipy_lbfgsb_test scipy_lbfgsb_test.cc LIBS ${optimizer_test_libs})
warmstart_add_test(reference_grid_test reference_grid_test.cc LIBS ${optimizer_test_libs})

# The C++ reference solver against SciPy's L-BFGS-B on recorded replanning problems (issue 28):
# a ctypes entry point to the cost, driven by Debian's python3-scipy.
add_library(warmstart_scipy_bridge SHARED scipy_bridge.cc)
target_link_libraries(warmstart_scipy_bridge PRIVATE warmstart_builtin_initializers warmstart_sim)
add_test(NAME optimizer.reference_matches_scipy
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scipy_reference_test.py
                 --bridge $<TARGET_FILE:warmstart_scipy_bridge>)
