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

foreach(module common mapping optimizer planning worlds sensors initializers learning sim reports sweep stress expert_data apps exports)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The layering of docs/architecture.md, over the real tree, and the checker itself over fixture
# trees that each break it one way.
set(layer_checker ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${layer_checker})
foreach(case_and_expect
        "upward|low/a.h: includes .high/b.h.: low/ .layer 0. may not include high/ .layer 1."
        "declared_upward|low/ .layer 0. may include high/ .layer 1.: not a lower layer"
        "unlisted|stray/c.h: its folder is not in the layer table")
  string(REPLACE "|" ";" parts "${case_and_expect}")
  list(GET parts 0 case)
  list(GET parts 1 expect)
  add_test(NAME layering.detects_${case}
           COMMAND ${CMAKE_COMMAND} -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/layering/${case}
                   -DCHECKER=${layer_checker} "-DEXPECT=${expect}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/expect_violation.cmake)
endforeach()

# Function multi-versioning only through WARMSTART_TARGET_CLONES, which sanitizer builds compile
# out (common/target_clones.h); the checker itself over fixtures that each break it.
set(clones_checker ${PROJECT_SOURCE_DIR}/cmake/check_target_clones.cmake)
add_test(NAME target_clones.only_in_macro
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${clones_checker})
foreach(case_and_expect "stray_clone|mapping/kernel.cc:2: function multi-versioning"
                        "stray_ifunc|sensors/resolver.cc:7: function multi-versioning"
                        "stray_target|learning/kernel.cc:2: function multi-versioning")
  string(REPLACE "|" ";" parts "${case_and_expect}")
  list(GET parts 0 case)
  list(GET parts 1 expect)
  add_test(NAME target_clones.detects_${case}
           COMMAND ${CMAKE_COMMAND} -DFIXTURE=${CMAKE_CURRENT_SOURCE_DIR}/target_clones/${case}
                   -DCHECKER=${clones_checker} "-DEXPECT=${expect}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/expect_violation.cmake)
endforeach()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(expect_clones ON)
else()
  set(expect_clones OFF)
endif()
add_test(NAME target_clones.guard
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
                 -DEXPECT_CLONES=${expect_clones} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_target_clones_guard.cmake)
