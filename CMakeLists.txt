# SPDX-License-Identifier: MIT
# hilbench: a hardware-in-the-loop bench in software.
cmake_minimum_required(VERSION 3.20)
project(hilbench VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
add_compile_options(-Wall -Wextra)

find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)

# QEMU 7.2 with our overlay, built from Debian's source package and cached outside the tree.
add_custom_target(qemu ALL
  COMMAND ${CMAKE_SOURCE_DIR}/emulator/build-qemu.sh > ${CMAKE_BINARY_DIR}/qemu-path.txt
  COMMAND sh -c "ln -sf \"$(tail -n 1 ${CMAKE_BINARY_DIR}/qemu-path.txt)\" ${CMAKE_BINARY_DIR}/bin/qemu-system-arm"
  COMMENT "qemu-system-arm 7.2 + hilbench overlay (cached by overlay hash)"
  VERBATIM USES_TERMINAL)

add_subdirectory(signals)
add_subdirectory(peripherals)
add_subdirectory(plant)
add_subdirectory(harness)
add_subdirectory(emulator/plugins)  # the coverage plugin (hil run --coverage)

# The flight firmware, cross-built for the chip once per board from one source. Its pin map
# (board_config.hpp) is generated from the board file by `hil board-header`, so an image and
# the bench's wiring of the same board cannot disagree. The paper rig's image is
# build/firmware/flight.{elf,bin,hex}; another board's build/firmware-BOARD/flight.*.
include(ExternalProject)
find_program(ARM_GCC arm-none-eabi-gcc REQUIRED)
set(HIL_FIRMWARE_BOARDS paper-rig stm32f072b-disco relocated)
list(APPEND HIL_FIRMWARE_BOARDS paper-rig-dshot)  # DShot300 ESCs: timer + DMA (firmware/src/esc_dshot.cpp)
list(APPEND HIL_FIRMWARE_BOARDS paper-rig-rc-sbus)  # the reference from an SBUS receiver (firmware/src/rc_input.cpp)
foreach(board IN LISTS HIL_FIRMWARE_BOARDS)
  set(header ${CMAKE_BINARY_DIR}/boards/${board}/board_config.hpp)
  add_custom_command(OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/boards/${board}
    COMMAND $<TARGET_FILE:hil> board-header ${CMAKE_SOURCE_DIR}/boards/${board}.yaml --out ${header}
    DEPENDS hil ${CMAKE_SOURCE_DIR}/boards/${board}.yaml ${CMAKE_SOURCE_DIR}/boards/mcu/stm32f072rb.yaml
    COMMENT "board_config.hpp of board ${board}"
    VERBATIM)
  add_custom_target(board_header_${board} DEPENDS ${header})
  if(board STREQUAL "paper-rig")
    set(fw_target firmware)
    set(fw_dir ${CMAKE_BINARY_DIR}/firmware)
  else()
    set(fw_target firmware_${board})
    set(fw_dir ${CMAKE_BINARY_DIR}/firmware-${board})
  endif()
  ExternalProject_Add(${fw_target}
    SOURCE_DIR ${CMAKE_SOURCE_DIR}/firmware
    BINARY_DIR ${fw_dir}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/firmware/toolchain-arm-none-eabi.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel
               -DHIL_BOARD_HEADER=${header}
    DEPENDS board_header_${board}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    USES_TERMINAL_BUILD ON)
endforeach()

# Register-level test images for the emulator tests: build/test-images/*.elf.
ExternalProject_Add(test_images
  SOURCE_DIR ${CMAKE_SOURCE_DIR}/tests/firmware
  BINARY_DIR ${CMAKE_BINARY_DIR}/test-images
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/firmware/toolchain-arm-none-eabi.cmake
             -DCMAKE_BUILD_TYPE=MinSizeRel
  BUILD_ALWAYS ON
  INSTALL_COMMAND "")

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
