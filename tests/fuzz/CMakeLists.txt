# SPDX-License-Identifier: MIT
# libFuzzer build of the fuzz targets (clang only; tests/fuzz/run.sh drives it, in a
# build folder outside the source tree).
cmake_minimum_required(VERSION 3.20)
project(hilbench_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(PkgConfig REQUIRED)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED)
set(src ${HIL_SOURCE_DIR}/harness/src)
# The harness's own sources, as hil_core has them, and what they need of the plant.
set(harness_sources ${src}/case_file.cpp ${src}/image.cpp ${src}/evaluate.cpp ${src}/plot.cpp ${src}/pattern.cpp
    ${src}/shards.cpp ${src}/signals.cpp ${src}/run_config.cpp ${HIL_SOURCE_DIR}/plant/src/rig_params.cpp)
foreach(t image case bundle merge)
  add_executable(fuzz_${t} fuzz_targets.cpp ${harness_sources})
  target_include_directories(fuzz_${t} PRIVATE ${src} ${HIL_SOURCE_DIR}/harness/include ${HIL_SOURCE_DIR}/firmware/link
                             ${HIL_SOURCE_DIR}/plant/include ${HIL_SOURCE_DIR}/peripherals/include)
  target_compile_definitions(fuzz_${t} PRIVATE HIL_LIBFUZZER HIL_FUZZ_TARGET=fuzz_${t} HIL_RIGS_DIR="${HIL_SOURCE_DIR}/cases/rigs"
                             HIL_SOURCE_DIR="${HIL_SOURCE_DIR}")
  target_compile_options(fuzz_${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${t} PRIVATE yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen PkgConfig::RE2 PkgConfig::BULLET)
endforeach()
