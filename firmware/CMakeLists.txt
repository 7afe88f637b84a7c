# SPDX-License-Identifier: MIT
# hilbench flight firmware for the STM32F072RB: flight.elf, flight.bin, flight.hex,
# with a flash/RAM budget check that fails the build.
cmake_minimum_required(VERSION 3.20)

# The toolchain defaults to the one beside this file. A relative path (as in
# -DCMAKE_TOOLCHAIN_FILE=firmware/toolchain-arm-none-eabi.cmake from the repository
# root) is resolved here, because CMake itself only looks in the build directory.
if(NOT CMAKE_TOOLCHAIN_FILE)
    set(CMAKE_TOOLCHAIN_FILE "${CMAKE_CURRENT_LIST_DIR}/toolchain-arm-none-eabi.cmake" CACHE FILEPATH "" FORCE)
elseif(NOT IS_ABSOLUTE "${CMAKE_TOOLCHAIN_FILE}" AND NOT EXISTS "${CMAKE_BINARY_DIR}/${CMAKE_TOOLCHAIN_FILE}")
    foreach(base "$ENV{PWD}" "${CMAKE_CURRENT_LIST_DIR}" "${CMAKE_CURRENT_LIST_DIR}/..")
        if(base AND EXISTS "${base}/${CMAKE_TOOLCHAIN_FILE}")
            get_filename_component(_toolchain "${base}/${CMAKE_TOOLCHAIN_FILE}" ABSOLUTE)
            set(CMAKE_TOOLCHAIN_FILE "${_toolchain}" CACHE FILEPATH "" FORCE)
            break()
        endif()
    endforeach()
endif()

project(hilbench_firmware VERSION 1 LANGUAGES CXX)

if(NOT CMAKE_SYSTEM_PROCESSOR STREQUAL "arm" OR NOT CMAKE_CXX_COMPILER MATCHES "arm-none-eabi-g\\+\\+")
    message(FATAL_ERROR "The firmware is cross-built only: configure with "
                        "-DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_LIST_DIR}/toolchain-arm-none-eabi.cmake")
endif()

# Budgets of the STM32F072RB (RM0091 §2.2.2) less the parameter page; RAM counts .data + .bss + .noinit + the stack reserve.
set(FLASH_BUDGET_BYTES 129024)  # 126 KiB: the last 2 KiB page holds the parameters
set(RAM_BUDGET_BYTES 16384)
set(LINKER_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/stm32f072rb.ld")

add_executable(flight
    src/board.cpp
    src/clock.cpp
    src/control.cpp
    src/observer.cpp
    src/param_store.cpp
    src/flash_page.cpp
    src/stack_watermark.cpp
    src/watchdog.cpp
    src/esc_pwm.cpp
    src/image_check.cpp
    src/i2c_master.cpp
    src/l3gd20.cpp
    src/lsm303dlhc.cpp
    src/main.cpp
    src/startup.cpp
    src/uart_link.cpp
)
set_target_properties(flight PROPERTIES
    SUFFIX ".elf"
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF
    LINK_DEPENDS "${LINKER_SCRIPT};${CMAKE_CURRENT_SOURCE_DIR}/cmake/seal_image.py"  # sealed after linking
)
target_include_directories(flight PRIVATE src link)
target_compile_options(flight PRIVATE
    -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
    -Os -g
    -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit
    -ffunction-sections -fdata-sections
    -Wall -Wextra -Wdouble-promotion -Wshadow -Wundef
)
target_link_options(flight PRIVATE
    -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
    -T${LINKER_SCRIPT}
    -nostartfiles
    --specs=nano.specs --specs=nosys.specs
    -Wl,--gc-sections
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/flight.map
    -Wl,--print-memory-usage
)
target_link_libraries(flight PRIVATE m)

# The image trailer (link/image_trailer_layout.hpp): filled in right after linking, so every
# image made from flight.elf carries its length and CRC-32 (the firmware checks it at boot).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(SEAL_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cmake/seal_image.py")  # also a LINK_DEPENDS of flight
add_custom_command(TARGET flight POST_BUILD
    COMMAND "${Python3_EXECUTABLE}" "${SEAL_SCRIPT}" "${CMAKE_OBJCOPY}" $<TARGET_FILE:flight>
    COMMENT "Sealing flight.elf: image length and CRC-32 into its trailer"
    VERBATIM
)

# Images and the budget check. The check runs before objcopy and removes stale
# images when it fails, so a failed budget never leaves a flashable file behind.
set(FLIGHT_BIN "${CMAKE_CURRENT_BINARY_DIR}/flight.bin")
set(FLIGHT_HEX "${CMAKE_CURRENT_BINARY_DIR}/flight.hex")
add_custom_command(
    OUTPUT "${FLIGHT_BIN}" "${FLIGHT_HEX}"
    COMMAND "${CMAKE_COMMAND}"
        -DSIZE_TOOL=${CMAKE_SIZE}
        -DELF=$<TARGET_FILE:flight>
        -DFLASH_BUDGET=${FLASH_BUDGET_BYTES}
        -DRAM_BUDGET=${RAM_BUDGET_BYTES}
        "-DSTALE_OUTPUTS=${FLIGHT_BIN};${FLIGHT_HEX}"
        -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake"
    COMMAND "${CMAKE_OBJCOPY}" -O binary $<TARGET_FILE:flight> "${FLIGHT_BIN}"
    COMMAND "${CMAKE_OBJCOPY}" -O ihex $<TARGET_FILE:flight> "${FLIGHT_HEX}"
    DEPENDS flight "${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_size.cmake"
    COMMENT "Checking flash/RAM budget and writing flight.bin, flight.hex"
    VERBATIM
)
# A test image for the boot-time check: flight.bin with bit 0 of offset 0x1C flipped, a
# reserved vector-table word (ARMv6-M ARM B1.5.3) the core never reads, so the image
# runs as usual and only its trailer no longer matches (tests/: firmware.image_bitflip).
set(FLIGHT_BITFLIP_BIN "${CMAKE_CURRENT_BINARY_DIR}/flight_bitflip.bin")
add_custom_command(
    OUTPUT "${FLIGHT_BITFLIP_BIN}"
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/flip_bit.py" "${FLIGHT_BIN}" "${FLIGHT_BITFLIP_BIN}" 0x1C 0
    DEPENDS "${FLIGHT_BIN}" "${CMAKE_CURRENT_SOURCE_DIR}/cmake/flip_bit.py"
    COMMENT "Writing flight_bitflip.bin (a test image whose trailer does not match)"
    VERBATIM
)
add_custom_target(flight_images ALL DEPENDS "${FLIGHT_BIN}" "${FLIGHT_HEX}" "${FLIGHT_BITFLIP_BIN}")
