find_package(GTest REQUIRED)
include(GoogleTest)

# warmstart_add_test(NAME source.cc LIBS lib...): one GoogleTest binary per source file.
function(warmstart_add_test name source)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "WARMSTART_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  if(WARMSTART_SANITIZE)
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/lsan_suppressions.cc)
  endif()
endfunction()

# The Python the script tests run in: Debian's (its python3-pandas, -scipy, -matplotlib; a python3
# earlier on PATH, e.g. a pyenv one, may lack them).
if(EXISTS /usr/bin/python3)
  set(WARMSTART_TEST_PYTHON /usr/bin/python3)
else()
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  set(WARMSTART_TEST_PYTHON ${Python3_EXECUTABLE})
endif()

foreach(module common mapping optimizer planning worlds sensors initializers learning sim reports sweep stress expert_data apps exports python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# warmstart_add_checker_tests(NAME CHECKER FIXTURES CASES "case|expected finding" ...): the
# CMake check CHECKER over the real tree (test NAME), and over each fixture tree FIXTURES/case,
# which breaks it one way (test NAME.detects_case: passes only when the check fails with a
# message matching the expected finding, tests/layering/expect_violation.cmake).
function(warmstart_add_checker_tests name checker fixtures)
  cmake_parse_arguments(ARG "" "" "CASES" ${ARGN})
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${checker})
  foreach(case_and_expect IN LISTS ARG_CASES)
    string(REPLACE "|" ";" parts "${case_and_expect}")
    list(GET parts 0 case)
    list(GET parts 1 expect)
    add_test(NAME ${name}.detects_${case}
             COMMAND ${CMAKE_COMMAND} -DFIXTURE=${fixtures}/${case} -DCHECKER=${checker}
                     "-DEXPECT=${expect}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/expect_violation.cmake)
  endforeach()
endfunction()

# The layering of docs/architecture.md.
warmstart_add_checker_tests(layering ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/layering CASES
  "upward|low/a.h: includes .high/b.h.: low/ .layer 0. may not include high/ .layer 1."
  "declared_upward|low/ .layer 0. may include high/ .layer 1.: not a lower layer"
  "unlisted|stray/c.h: its folder is not in the layer table")

# Function multi-versioning only through WARMSTART_TARGET_CLONES, which sanitizer builds compile
# out (common/target_clones.h).
warmstart_add_checker_tests(target_clones.only_in_macro
  ${PROJECT_SOURCE_DIR}/cmake/check_target_clones.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/target_clones CASES
  "stray_clone|mapping/kernel.cc:2: function multi-versioning"
  "stray_ifunc|sensors/resolver.cc:7: function multi-versioning"
  "stray_target|learning/kernel.cc:2: function multi-versioning")
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(expect_clones ON)
else()
  set(expect_clones OFF)
endif()
add_test(NAME target_clones.guard
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
                 -DEXPECT_CLONES=${expect_clones} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_target_clones_guard.cmake)
