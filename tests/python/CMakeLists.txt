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
