warmstart_add_test(recorder_test recorder_test.cc LIBS warmstart_expert_data GTest::gmock)
