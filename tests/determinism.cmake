# SPDX-License-Identifier: MIT
# Same firmware + same case = byte-identical trace and event log.
#   cmake -DHIL=path -DCASE=file -DOUT=dir [-DEXTRA="--board;B;--image;F"] [-DUART=uart2_tx.tsv] -P determinism.cmake
if(NOT DEFINED UART)
  set(UART uart1_tx.tsv)  # the link USART's bytes: uartN_tx.tsv for USARTN
endif()
foreach(run a b)
  execute_process(COMMAND ${HIL} run ${CASE} ${EXTRA} --out ${OUT}/${run} --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if(rc GREATER 1)
    message(FATAL_ERROR "run ${run} failed (exit ${rc}): ${HIL} run ${CASE} --out ${OUT}/${run}\n${o}${e}")
  endif()
endforeach()
foreach(f trace.csv events.tsv ${UART})
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/a/${f} ${OUT}/b/${f} RESULT_VARIABLE diff)
  if(diff)
    message(FATAL_ERROR "${f} differs between two runs of ${CASE}: compare ${OUT}/a/${f} and ${OUT}/b/${f}")
  endif()
endforeach()
file(SIZE ${OUT}/a/trace.csv size)
if(size LESS 1000)
  message(FATAL_ERROR "trace.csv is suspiciously small (${size} bytes): ${OUT}/a/trace.csv")
endif()
message(STATUS "identical: trace.csv (${size} bytes), events.tsv, ${UART}")
