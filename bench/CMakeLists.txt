# SPDX-License-Identifier: MIT
# Benchmarks: measured as ratios within one run, never asserted in tests.
add_executable(hil_bench hil_bench.cpp)
target_link_libraries(hil_bench PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(hil_bench PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(hil_bench hil)
