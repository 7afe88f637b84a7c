# SPDX-License-Identifier: MIT
# Virtual time and the sensors' physical inputs: the one header the plant and the chip
# models share (neither links the other).
add_library(hil_signals INTERFACE)
target_include_directories(hil_signals INTERFACE include)
