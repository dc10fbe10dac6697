warmstart_add_test(statistics_test statistics_test.cc LIBS warmstart_reports)
warmstart_add_test(run_records_test run_records_test.cc LIBS warmstart_reports GTest::gmock)
warmstart_add_test(planning_table_test planning_table_test.cc LIBS warmstart_reports GTest::gmock)
warmstart_add_test(solves_table_test solves_table_test.cc LIBS warmstart_reports GTest::gmock)
