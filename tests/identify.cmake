# SPDX-License-Identifier: MIT
# Identification closes the loop: the model fitted from an identify-mode run on the
# rig must match the model the rig's physical parameters imply (E2 mapping).
#   cmake -DHIL=path -DCASE=file -DOUT=dir -P identify.cmake
execute_process(COMMAND ${HIL} run ${CASE} --out ${OUT} --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run failed (exit ${rc}): ${HIL} run ${CASE} --out ${OUT}\n${o}${e}")
endif()
execute_process(COMMAND ${HIL} identify ${OUT} --against-rig RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "identified model does not match the rig (exit ${rc}): ${HIL} identify ${OUT} --against-rig\n${o}${e}")
endif()
message(STATUS "${o}")
