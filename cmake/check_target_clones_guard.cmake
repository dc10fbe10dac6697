# Checks that WARMSTART_TARGET_CLONES (common/target_clones.h) expands to nothing in sanitizer
# builds and to the clones otherwise, by preprocessing a probe with the project's compiler:
#   cmake -DROOT=<source root> -DCXX=<C++ compiler> [-DEXPECT_CLONES=ON|OFF] [-DWORK_DIR=<dir>] -P ...
# EXPECT_CLONES: whether a plain build of this compiler makes clones (GCC on x86-64). The probe
# is written to WORK_DIR (default: the current directory).
cmake_minimum_required(VERSION 3.16)
if(NOT DEFINED ROOT OR NOT DEFINED CXX)
  message(FATAL_ERROR "usage: cmake -DROOT=<source root> -DCXX=<compiler> -P check_target_clones_guard.cmake")
endif()
if(NOT DEFINED WORK_DIR)
  set(WORK_DIR "${CMAKE_CURRENT_BINARY_DIR}")
endif()
set(probe "${WORK_DIR}/target_clones_probe.cc")
file(WRITE "${probe}" "#include \"common/target_clones.h\"\nexpands_to: WARMSTART_TARGET_CLONES\n")

# The expansion of the macro under `flags` (a list), into `out_var`.
function(expansion out_var)
  execute_process(COMMAND "${CXX}" -E -P -x c++ ${ARGN} -I "${ROOT}" "${probe}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${CXX} -E ${ARGN}: failed (${rc}):\n${err}")
  endif()
  if(NOT out MATCHES "expands_to:([^\n]*)")
    message(FATAL_ERROR "${CXX} -E ${ARGN}: no probe line in its output:\n${out}")
  endif()
  string(STRIP "${CMAKE_MATCH_1}" value)
  set(${out_var} "${value}" PARENT_SCOPE)
endfunction()

set(findings "")
foreach(flags "-fsanitize=thread" "-fsanitize=address" "-fsanitize=address,undefined"
              "-DWARMSTART_NO_TARGET_CLONES")
  expansion(value ${flags})
  if(NOT value STREQUAL "")
    string(APPEND findings "with ${flags}, WARMSTART_TARGET_CLONES expands to \"${value}\": "
           "sanitizer builds must compile the baseline only (the ifunc resolver runs before "
           "the sanitizer's runtime exists)\n")
  endif()
endforeach()
# The control: without a sanitizer the macro is not empty, so the probe above can tell.
expansion(plain)
if(EXPECT_CLONES AND NOT plain MATCHES "target_clones")
  string(APPEND findings "without a sanitizer, WARMSTART_TARGET_CLONES expands to \"${plain}\", "
         "expected the target_clones attribute (is the probe reading the right header?)\n")
endif()
if(findings)
  message(FATAL_ERROR "${findings}")
endif()
message("target_clones guard: empty under -fsanitize=thread/address and "
        "WARMSTART_NO_TARGET_CLONES; plain: \"${plain}\"")
