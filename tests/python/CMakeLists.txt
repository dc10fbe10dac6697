# The Python package's tests (pytest, in Debian's python3), one ctest test per file, each against
# the package in the build tree (PYTHONPATH=<build>/python) and the CLI built beside it.
if(NOT TARGET warmstart_python)
  return()
endif()
file(GLOB python_test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file IN LISTS python_test_files)
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${WARMSTART_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${file})
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WARMSTART_BIN=$<TARGET_FILE:warmstart>;WARMSTART_SOURCE_DIR=${PROJECT_SOURCE_DIR};WARMSTART_TEST_WORK=${CMAKE_CURRENT_BINARY_DIR}/work-${name}")
endforeach()

# The one contract suite (tests/initializers/initializer_contract_test.cc) over initializers
# written in Python, loaded as the CLI's --plugin FILE.py loads them.
add_test(NAME initializer_contract.python
         COMMAND initializer_contract_test --gtest_filter=*/python_*)
set_tests_properties(initializer_contract.python PROPERTIES ENVIRONMENT
  "WARMSTART_CONTRACT_PLUGINS=${CMAKE_CURRENT_SOURCE_DIR}/contract_initializers.py;WARMSTART_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] [1-9]"
  FAIL_REGULAR_EXPRESSION "\\[  FAILED  \\]")
# ... and it fails on one that breaks the contract.
add_test(NAME initializer_contract.python_detects
         COMMAND initializer_contract_test --gtest_filter=*/python_too_slow)
set_tests_properties(initializer_contract.python_detects PROPERTIES ENVIRONMENT
  "WARMSTART_CONTRACT_PLUGINS=${CMAKE_CURRENT_SOURCE_DIR}/contract_violating_initializer.py"
  PASS_REGULAR_EXPRESSION "FAILED.*FiniteCandidatesOfTheRightShapeOnEveryProblem/python_too_slow")
