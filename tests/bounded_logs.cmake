# SPDX-License-Identifier: MIT
# Runs a case and checks that the recordings a misbehaving firmware could grow stay small:
# each named bundle file at most MAX_BYTES, and none capped (status.json "capped": []).
#   cmake -DCOMMAND="hil;run;case;--image;elf;--out;dir" -DOUT=dir -DFILES="events.tsv;qemu.log"
#         -DMAX_BYTES=N -P bounded_logs.cmake
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE ";" " " shown "${COMMAND}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "expected exit 0, got ${rc}\ncommand: ${shown}\noutput:\n${out}${err}")
endif()
foreach(f ${FILES})
  file(SIZE "${OUT}/${f}" size)
  if(size GREATER MAX_BYTES)
    message(FATAL_ERROR "${f} is ${size} bytes, expected at most ${MAX_BYTES}\ncommand: ${shown}")
  endif()
  message(STATUS "ok: ${f} is ${size} bytes (at most ${MAX_BYTES})")
endforeach()
file(READ "${OUT}/status.json" status)
if(NOT status MATCHES "\"capped\": \\[\\]")
  message(FATAL_ERROR "a recording was capped:\n${status}\ncommand: ${shown}")
endif()
