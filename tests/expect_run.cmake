# SPDX-License-Identifier: MIT
# Runs one command and checks its exit code and output, CMake RunCMake style:
# on failure it prints the expected beside the actual and the command to rerun.
#   cmake -DCOMMAND="a;b;c" -DEXPECT_EXIT=N [-DEXPECT_REGEX=re] [-DEXPECT_FILE=path] -P expect_run.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE ";" " " shown "${COMMAND}")
set(all "${out}${err}")
if(NOT rc STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "expected exit ${EXPECT_EXIT}, got ${rc}\ncommand: ${shown}\noutput:\n${all}")
endif()
if(DEFINED EXPECT_REGEX AND NOT all MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "output does not match /${EXPECT_REGEX}/\ncommand: ${shown}\noutput:\n${all}")
endif()
if(DEFINED EXPECT_FILE AND NOT EXISTS "${EXPECT_FILE}")
  message(FATAL_ERROR "expected ${EXPECT_FILE} to exist\ncommand: ${shown}\noutput:\n${all}")
endif()
message(STATUS "ok: exit ${rc}: ${shown}")
