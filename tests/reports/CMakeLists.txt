warmstart_add_test(statistics_test statistics_test.cc LIBS warmstart_reports)
warmstart_add_test(run_records_test run_records_test.cc LIBS warmstart_reports GTest::gmock)
warmstart_add_test(planning_table_test planning_table_test.cc LIBS warmstart_reports GTest::gmock)
warmstart_add_test(calibration_table_test calibration_table_test.cc LIBS warmstart_reports
                   GTest::gmock)
warmstart_add_test(solves_table_test solves_table_test.cc LIBS warmstart_reports GTest::gmock)
warmstart_add_test(runs_csv_test runs_csv_test.cc LIBS warmstart_reports)
warmstart_add_test(protocol_check_test protocol_check_test.cc LIBS warmstart_reports GTest::gmock)

# scripts/solver_sensitivity.py (the solver-sensitivity study's tables) on synthetic sweeps with
# known answers, in Debian's Python (numpy, matplotlib).
add_test(NAME reports.solver_sensitivity
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/solver_sensitivity_test.py
                 --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/solver-sensitivity-work)

# scripts/headline_table.py (the main job's headline table) on hand-written planning reports:
# rows, change text, the 12-row limit, input errors. Standard library only.
add_test(NAME reports.headline_table
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/headline_table_test.py
                 --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/headline-table-work)

# scripts/paper_summary.py's three-valued verdicts and TOST reading, and
# scripts/variance_components.py's analysis of variance, on hand-computed cases.
add_test(NAME reports.paper_summary
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paper_summary_test.py
                 --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/paper-summary-work)

# scripts/plot_report.py's flight figure on a hand-written trace: title from the trace's flight,
# axes in metres, the legend outside the axes (matplotlib).
add_test(NAME reports.plot_report_flight
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plot_report_flight_test.py
                 --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/plot-report-flight-work)
