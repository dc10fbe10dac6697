# Runs the check CHECKER (cmake/check_layers.cmake, cmake/check_target_clones.cmake) on the
# fixture tree FIXTURE and passes only when the check fails with a message matching EXPECT: the
# checker's own test.
execute_process(COMMAND "${CMAKE_COMMAND}" -DROOT=${FIXTURE} -P ${CHECKER}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "the check passed on ${FIXTURE}, which breaks what it checks:\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT}")
  message(FATAL_ERROR "the check failed on ${FIXTURE} without the expected finding "
                      "\"${EXPECT}\":\n${out}${err}")
endif()
message("as expected: ${err}")
