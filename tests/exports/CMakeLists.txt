# The export formats of `warmstart report` end to end, in Debian's Python (python3-pandas: a
# python3 earlier on PATH, e.g. a pyenv one, may lack it).
add_test(NAME exports.end_to_end
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/exports-work)
# The HTML report in headless Chromium (skipped, saying why, when no browser can start).
add_test(NAME exports.html_in_chromium
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/html-work)
set_tests_properties(exports.html_in_chromium PROPERTIES SKIP_RETURN_CODE 77)

# Merged sweeps under different rules: refused by report, every export and load_runs; compared
# with the differing keys listed under --allow-mixed (three real one-flight sweeps).
add_test(NAME exports.mixed_rules
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mixed_rules_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/mixed-rules-work)
# The HTML report's size (one plotly.js per page, bytes per flight) and its top views' planner
# styles, legend groups and path decimation (python3-plotly).
add_test(NAME exports.html_size
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/html_size_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/html-size-work)
# The C++ (report) and Python (load_runs) mixed-rules checks name the same differing keys, with
# the same values, on one real sweep copied into three directories that differ in several kinds
# of keys (rules, camera.num_threads, planners' own keys, sweep.json keys, no sweep.json).
add_test(NAME exports.rule_keys_agree
         COMMAND ${WARMSTART_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rule_keys_agree_test.py
                 --bin $<TARGET_FILE:warmstart> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/rule-keys-agree-work)
