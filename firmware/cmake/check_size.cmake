# SPDX-License-Identifier: MIT
# Prints the firmware's flash/RAM use (arm-none-eabi-size, Berkeley format) and fails
# when flash (text + data) or RAM (data + bss, which includes .noinit and the stack
# reserve) exceeds its budget. Run with cmake -P; inputs: SIZE_TOOL ELF FLASH_BUDGET
# RAM_BUDGET STALE_OUTPUTS.
foreach(var SIZE_TOOL ELF FLASH_BUDGET RAM_BUDGET)
    if(NOT DEFINED ${var})
        message(FATAL_ERROR "check_size.cmake: ${var} not set")
    endif()
endforeach()

execute_process(
    COMMAND "${SIZE_TOOL}" --format=berkeley -d "${ELF}"
    OUTPUT_VARIABLE size_out
    RESULT_VARIABLE size_rc
)
if(NOT size_rc EQUAL 0)
    message(FATAL_ERROR "${SIZE_TOOL} failed on ${ELF} (exit ${size_rc})")
endif()
message("${size_out}")

# Second line: text data bss dec hex filename
string(REGEX MATCH "\n[ \t]*([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" matched "${size_out}")
if(NOT matched)
    message(FATAL_ERROR "cannot parse the output of ${SIZE_TOOL}:\n${size_out}")
endif()
set(text ${CMAKE_MATCH_1})
set(data ${CMAKE_MATCH_2})
set(bss ${CMAKE_MATCH_3})
math(EXPR flash_used "${text} + ${data}")
math(EXPR ram_used "${data} + ${bss}")
math(EXPR flash_pct "100 * ${flash_used} / ${FLASH_BUDGET}")
math(EXPR ram_pct "100 * ${ram_used} / ${RAM_BUDGET}")
message("flight.elf: flash ${flash_used} / ${FLASH_BUDGET} bytes (${flash_pct}%), "
        "RAM ${ram_used} / ${RAM_BUDGET} bytes (${ram_pct}%, data + bss + noinit + stack reserve)")

set(failures "")
if(flash_used GREATER FLASH_BUDGET)
    string(APPEND failures "flash: ${flash_used} bytes used, budget ${FLASH_BUDGET}\n")
endif()
if(ram_used GREATER RAM_BUDGET)
    string(APPEND failures "RAM: ${ram_used} bytes used, budget ${RAM_BUDGET}\n")
endif()
if(failures)
    if(DEFINED STALE_OUTPUTS)
        file(REMOVE ${STALE_OUTPUTS})
    endif()
    message(FATAL_ERROR "firmware over budget:\n${failures}")
endif()
