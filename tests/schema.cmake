# SPDX-License-Identifier: MIT
# docs/CASES.md (docs/BOARDS.md) is what `hil schema` (`hil schema --boards`) prints from the
# loaders' own tables: the docs stay true.
#   cmake -DHIL=hil -DDOC=docs/CASES.md [-DARGS=--boards] -P schema.cmake
execute_process(COMMAND ${HIL} schema ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE now)
file(READ ${DOC} doc)
if(NOT rc EQUAL 0 OR NOT now STREQUAL doc)
  message(FATAL_ERROR "${DOC} is stale: regenerate it with `build/bin/hil schema ${ARGS} > ${DOC}`")
endif()
message(STATUS "ok: ${DOC} matches hil schema ${ARGS}")
