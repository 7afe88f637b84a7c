# SPDX-License-Identifier: MIT
# The run configuration, shared by the CLI and the in-emulator session.
add_library(hil_runconfig STATIC src/run_config.cpp src/signals.cpp src/input_schedule.cpp)
target_include_directories(hil_runconfig PUBLIC include)
target_link_libraries(hil_runconfig PUBLIC hil_plant hil_peripherals nlohmann_json::nlohmann_json)
target_sources(hil_runconfig PRIVATE src/runtime/esc_protocol.cpp)  # ESC protocols: the board loader's and the session's decoders
target_sources(hil_runconfig PRIVATE src/runtime/fault_types.cpp)   # the fault table: the case loader's schema and the session's effects

# The library QEMU's hil-bridge loads: chip models + sensors + rig + recorder.
add_library(hilrig SHARED src/session.cpp src/capped_file.cpp src/bridge_entry.cpp src/runtime/board_sensors.cpp src/runtime/board_wiring.cpp src/runtime/fault_injector.cpp src/runtime/finding_report.cpp src/runtime/input_driver.cpp src/runtime/firmware_reports.cpp src/runtime/link_partner.cpp src/runtime/pin_observer.cpp src/runtime/plant_stepper.cpp src/runtime/recorder.cpp src/runtime/run_status.cpp)
target_link_libraries(hilrig PRIVATE hil_runconfig)
set_target_properties(hilrig PROPERTIES CXX_VISIBILITY_PRESET hidden)

# The harness: cases, images, emulator runs, evaluation; and its CLI.
add_library(hil_core STATIC src/yaml_reader.cpp src/board_file.cpp src/board_header.cpp src/case_file.cpp src/case_inputs.cpp src/image.cpp src/evaluate.cpp src/pin_timeline.cpp src/pin_criteria.cpp src/bundle_report.cpp src/export.cpp src/report.cpp src/identify.cpp src/plot.cpp src/runner.cpp src/pattern.cpp src/children.cpp src/shards.cpp)
target_sources(hil_core PRIVATE src/image_trailer.cpp)  # the gate's image trailer check
target_sources(hil_core PRIVATE src/case_matrix.cpp src/campaign_stats.cpp)  # case matrices and campaign statistics
target_sources(hil_core PRIVATE src/rc_frames.cpp src/rc_inputs.cpp)  # RC receivers as case inputs (SBUS, CRSF, PPM, PWM)
# Firmware coverage (hil run --coverage): the plugin's counts on the ELF's DWARF through libdw.
target_sources(hil_core PRIVATE src/coverage.cpp src/coverage_image.cpp src/coverage_report.cpp src/coverage_criteria.cpp)
pkg_check_modules(LIBDW REQUIRED IMPORTED_TARGET libdw)
target_include_directories(hil_core PUBLIC src ${CMAKE_SOURCE_DIR}/firmware/link)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2)
target_link_libraries(hil_core PUBLIC hil_runconfig yaml-cpp Eigen3::Eigen PRIVATE PkgConfig::RE2 PkgConfig::LIBDW)
target_compile_definitions(hil_core PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
find_package(CLI11 2.1 CONFIG REQUIRED)  # the command line's parser (header-only, Debian's libcli11-dev)
add_executable(hil src/hil_main.cpp src/cli_suite.cpp src/cli_options.cpp)
target_link_libraries(hil PRIVATE hil_core CLI11::CLI11)
# hil tune: derivative-free constrained optimisation (NLopt's COBYLA, Debian's libnlopt-dev)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET GLOBAL nlopt)  # GLOBAL: tests/ links it too
find_package(Threads REQUIRED)
target_sources(hil PRIVATE src/cli_tune.cpp)
target_link_libraries(hil PRIVATE PkgConfig::NLOPT Threads::Threads)
add_dependencies(hil hilrig qemu)  # the images are built by `all` (top-level CMakeLists.txt)
