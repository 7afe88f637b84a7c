# SPDX-License-Identifier: MIT
# CMake toolchain file: bare-metal Cortex-M0 (STM32F072RB) with arm-none-eabi-gcc and newlib-nano.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(ARM_NONE_EABI_GCC arm-none-eabi-gcc REQUIRED)
get_filename_component(_arm_toolchain_bin "${ARM_NONE_EABI_GCC}" DIRECTORY)

set(CMAKE_C_COMPILER "${_arm_toolchain_bin}/arm-none-eabi-gcc")
set(CMAKE_CXX_COMPILER "${_arm_toolchain_bin}/arm-none-eabi-g++")
set(CMAKE_ASM_COMPILER "${_arm_toolchain_bin}/arm-none-eabi-gcc")
set(CMAKE_OBJCOPY "${_arm_toolchain_bin}/arm-none-eabi-objcopy" CACHE FILEPATH "objcopy for the target")
set(CMAKE_SIZE "${_arm_toolchain_bin}/arm-none-eabi-size" CACHE FILEPATH "size for the target")

# Compiler checks cannot link a bare-metal executable without a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Core selection applies to everything, including CMake's own compiler checks.
set(CMAKE_C_FLAGS_INIT "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
set(CMAKE_ASM_FLAGS_INIT "-mcpu=cortex-m0 -mthumb")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
