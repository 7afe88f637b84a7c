# SPDX-License-Identifier: MIT
# The TCG plugin of `hil run --coverage` (build/lib/libhil_coverage.so), compiled against the
# qemu-plugin.h of the cached QEMU that emulator/build-qemu.sh built (it copies the header
# to <cache>/qemu-<key>/include; build/qemu-include links there).
set(qemu_include ${CMAKE_BINARY_DIR}/qemu-include)
add_custom_target(qemu_plugin_header
  COMMAND sh -c "ln -sfn \"$(dirname \"$(dirname \"$(tail -n 1 ${CMAKE_BINARY_DIR}/qemu-path.txt)\")\")/include\" ${qemu_include}"
  COMMENT "qemu-plugin.h of the cached QEMU"
  VERBATIM)
add_dependencies(qemu_plugin_header qemu)
add_library(hil_coverage MODULE hil_coverage.c)
target_include_directories(hil_coverage PRIVATE ${qemu_include})
target_compile_options(hil_coverage PRIVATE -O2 -std=gnu11)
set_target_properties(hil_coverage PROPERTIES C_VISIBILITY_PRESET hidden)
add_dependencies(hil_coverage qemu_plugin_header)
