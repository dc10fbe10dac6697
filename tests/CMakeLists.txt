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

foreach(module common mapping optimizer worlds sensors initializers sim learning reports sweep stress apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
