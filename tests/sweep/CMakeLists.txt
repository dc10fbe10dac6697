warmstart_add_test(sweep_config_test sweep_config_test.cc LIBS warmstart_sweep GTest::gmock)
warmstart_add_test(sweep_runner_test sweep_runner_test.cc LIBS warmstart_sweep GTest::gmock)
