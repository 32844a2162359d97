# Runs a program and checks its exit status and that its output (stdout and stderr) matches a
# regular expression. Arguments: COMMAND (a ;-list), EXPECT_RC, EXPECT_OUTPUT.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "exit status ${rc}, expected ${EXPECT_RC}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "the output does not match '${EXPECT_OUTPUT}':\nstdout:\n${out}\nstderr:\n${err}")
endif()
message(STATUS "ok: exit status ${rc}, output matches '${EXPECT_OUTPUT}'")
