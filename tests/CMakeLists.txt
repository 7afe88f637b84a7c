# SPDX-License-Identifier: MIT
# Unit tests per part, emulator tests with register-level test images, and
# every case under cases/ as a ctest test with its labels.
add_executable(unit_tests
  unit/test_stm32f0_rcc.cpp unit/test_stm32f0_i2c.cpp unit/test_stm32f0_tim.cpp unit/test_stm32f0_tim_input.cpp
  unit/test_stm32f0_usart.cpp unit/test_link_protocol.cpp unit/test_inputs.cpp unit/test_hinge_rig.cpp
  unit/test_control.cpp unit/test_param_store.cpp unit/test_stm32f0_misc.cpp unit/test_stm32f0_dma.cpp
  unit/test_stm32f072.cpp unit/test_sensor_pins.cpp unit/test_sensor_fifo.cpp unit/test_recordings.cpp unit/test_fail_closed.cpp
  unit/test_image_trailer.cpp unit/test_board_file.cpp unit/test_case_keys.cpp
  unit/test_findings.cpp
  unit/test_stm32f0_crc.cpp unit/test_stm32f0_spi.cpp unit/test_stm32f0_adc.cpp unit/test_stm32f0_dac.cpp
  unit/test_fault_types.cpp unit/test_run_records.cpp unit/test_link_partner.cpp unit/test_board_runtime.cpp
  unit/test_case_inputs.cpp
  unit/test_pin_timeline.cpp
  unit/test_stm32f0_usart_frames.cpp
  unit/test_stm32f0_rtc.cpp
  unit/test_stm32f0_pwr.cpp
  unit/test_esc_protocol.cpp
  unit/test_stm32f0_comp.cpp
  unit/test_stm32f0_i2c_slave.cpp
  unit/test_i2c_master_inputs.cpp
  unit/test_stm32f0_lowpower.cpp
  unit/test_reset_values.cpp
  unit/test_case_matrix.cpp
  unit/test_rc_inputs.cpp
  # the firmware's pure control code, compiled for the host
  ${CMAKE_SOURCE_DIR}/firmware/src/control.cpp ${CMAKE_SOURCE_DIR}/firmware/src/observer.cpp
  ${CMAKE_SOURCE_DIR}/firmware/src/param_store.cpp
  # the session's parts and its capped recordings (the session itself runs inside QEMU)
  ${CMAKE_SOURCE_DIR}/harness/src/capped_file.cpp ${CMAKE_SOURCE_DIR}/harness/src/runtime/board_sensors.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/board_wiring.cpp ${CMAKE_SOURCE_DIR}/harness/src/runtime/fault_injector.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/finding_report.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/firmware_reports.cpp ${CMAKE_SOURCE_DIR}/harness/src/runtime/link_partner.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/input_driver.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/pin_observer.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/plant_stepper.cpp ${CMAKE_SOURCE_DIR}/harness/src/runtime/recorder.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/runtime/run_status.cpp)
target_include_directories(unit_tests PRIVATE unit ${CMAKE_SOURCE_DIR}/harness/src ${CMAKE_SOURCE_DIR}/firmware/link
  ${CMAKE_SOURCE_DIR}/firmware/src)
target_link_libraries(unit_tests PRIVATE hil_core GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE HIL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

set(HIL $<TARGET_FILE:hil>)
set(TEST_OUT ${CMAKE_BINARY_DIR}/test-out)

# hil_add_case(FILE [IMAGE path] [NAME name] [LABELS ...]): one ctest per case file;
# labels come from the case's `labels: [...]` line plus the extra LABELS.
function(hil_add_case file)
  cmake_parse_arguments(A "" "IMAGE;NAME" "LABELS" ${ARGN})
  get_filename_component(stem ${file} NAME_WE)
  if(NOT A_NAME)
    set(A_NAME case.${stem})
  endif()
  file(STRINGS ${file} label_line REGEX "^labels:")
  set(labels ${A_LABELS})
  if(label_line)
    string(REGEX REPLACE "^labels:[ ]*\\[(.*)\\].*" "\\1" l "${label_line}")
    string(REPLACE "," ";" l "${l}")
    foreach(x ${l})
      string(STRIP "${x}" x)
      list(APPEND labels ${x})
    endforeach()
  endif()
  set(cmd ${HIL} run ${file} --out ${TEST_OUT}/${A_NAME})
  if(A_IMAGE)
    list(APPEND cmd --image ${A_IMAGE})
  endif()
  add_test(NAME ${A_NAME} COMMAND ${cmd})
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${labels}" TIMEOUT 600)
endfunction()

file(GLOB_RECURSE case_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.yaml)
list(FILTER case_files EXCLUDE REGEX "/cases/rigs/")
list(FILTER case_files EXCLUDE REGEX "/cases/campaigns/")  # matrices of hundreds of runs: hil suite cases/campaigns
foreach(f ${case_files})
  hil_add_case(${f})
endforeach()
# The firmware's boot-time image check, on an image with one bit flipped after sealing.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/cases/image_bitflip.yaml IMAGE ${CMAKE_BINARY_DIR}/firmware/flight_bitflip.bin
  NAME firmware.image_bitflip)
# Fig. 7 with the ESCs on DShot300 (board paper-rig-dshot): the flight firmware built for it
# sends DShot frames by timer and DMA; Fig. 7's criteria and fig7_cnf's response within 2 %.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/cases/fig7_cnf_dshot.yaml IMAGE ${CMAKE_BINARY_DIR}/firmware-paper-rig-dshot/flight.elf
  NAME case.fig7_cnf_dshot)
# Fig. 7 from an SBUS receiver (board paper-rig-rc-sbus): the flight firmware built for it takes
# its reference from channel 2 on USART2; Fig. 7's criteria, and (rc.fig7_sbus_within_2pct) its
# step response within 2 % of fig7_cnf's over the link, both run here. With channel 2 held at
# 1500 us (0 rad) the same image never steps, whatever the link sends: the reference is the receiver's.
set(RC_IMAGE ${CMAKE_BINARY_DIR}/firmware-paper-rig-rc-sbus/flight.elf)
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/cases/fig7_cnf_rc_sbus.yaml IMAGE ${RC_IMAGE} NAME case.fig7_cnf_rc_sbus)
add_test(NAME rc.fig7_sbus_within_2pct
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/rc_within_2pct.py ${HIL} ${TEST_OUT}/rc_within_2pct
          ${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml ${CMAKE_CURRENT_SOURCE_DIR}/cases/fig7_cnf_rc_sbus.yaml ${RC_IMAGE})
set_tests_properties(rc.fig7_sbus_within_2pct PROPERTIES LABELS "paper;board;rc" TIMEOUT 900)
add_test(NAME rc.sbus_channel_held_never_steps
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/rc_sbus_channel_held.yaml;--image;${RC_IMAGE};--out;${TEST_OUT}/rc_sbus_channel_held"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL rise_time_s" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(rc.sbus_channel_held_never_steps PROPERTIES LABELS "board;rc")
# SBUS failsafe flags from 6 s: the firmware flies the stick's centre (0 rad), not the last value.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/cases/rc_sbus_failsafe.yaml IMAGE ${RC_IMAGE} NAME rc.sbus_failsafe_to_centre)
# The crash record of a HardFault (a bus error on I2C1): cause 3 and a stacked PC inside
# the I2C driver, looked up in the ELF's symbols.
find_program(ARM_NM arm-none-eabi-nm REQUIRED)
add_test(NAME firmware.crash_record_names_the_faulting_function
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/fault/hardfault_bus_error.yaml
          -DELF=${CMAKE_BINARY_DIR}/firmware/flight.elf -DNM=${ARM_NM} -DOUT=${TEST_OUT}/crash_record
          "-DFUNCTION_REGEX=^I2cMaster::" -P ${CMAKE_CURRENT_SOURCE_DIR}/crash_record.cmake)
set_tests_properties(firmware.crash_record_names_the_faulting_function PROPERTIES LABELS "fault;firmware" TIMEOUT 600)

# Emulator tests: register-level test images (tests/firmware) on their cases.
set(IMAGES ${CMAKE_BINARY_DIR}/test-images)
foreach(image systick_wfi unmodelled_access spin_irq_off iwdg_reset dma hal_poll gyro_drdy
              i2c_nack gyro_bdu pwm_ccr uart_timing pll_timer flash_persist css_nmi poll_unmodelled spi_crc gpio_inputs tim_capture
              hal_delay i2c_poll poll_idle_gpio poll_idle_usb)
  hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/${image}.yaml IMAGE ${IMAGES}/${image}.elf NAME emulator.${image})
endforeach()
# The ADC (RM0091 13) with the temperature sensor, VREFINT and a pin the board drives.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/adc.yaml IMAGE ${IMAGES}/adc.elf NAME emulator.adc)
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/pins.yaml IMAGE ${IMAGES}/pins.elf NAME emulator.pins)
# Its trace_pins columns against the image's own timing (LD3 toggles every 100 ms; PA8 is TIM1_CH1).
add_test(NAME emulator.pins_trace_columns COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_trace_pins.py ${TEST_OUT}/emulator.pins/trace.csv)
set_tests_properties(emulator.pins_trace_columns PROPERTIES LABELS emulator DEPENDS emulator.pins)
# USART2 frame formats (RM0091 27): parity, 9 bits, half-duplex, CMF, RTOF, PE from the bench.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/usart_frames.yaml IMAGE ${IMAGES}/usart_frames.elf NAME emulator.usart_frames)
# ESC protocols at the pins: DShot frames from TIM3's DMA burst (good, wrong CRC, 15 bits,
# telemetry bit) and a OneShot125 pulse, decoded by the board's ESC inputs.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/esc_frames.yaml IMAGE ${IMAGES}/esc_frames.elf NAME emulator.esc_frames)
# PWR and the RTC (RM0091 5, 22): calendar on the LSI, its second against TIM3, alarm A on NVIC line 2.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/rtc_pwr.yaml IMAGE ${IMAGES}/rtc_pwr.elf NAME emulator.rtc_pwr)
# The low-power modes (RM0091 5.3): Stop until the RTC wakeup timer, Standby left by WKUP1, sleep-on-exit.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/lowpower.yaml IMAGE ${IMAGES}/lowpower.elf NAME emulator.lowpower)

# The fast-forward of polling loops (issue 18; emulator/overlay/hw/misc/hil_fastfwd.c). Loops of
# many instruction forms give their results and SysTick count; most of their instructions are
# run forward (QEMU's own count, HIL_FFWD_STATS); and every `hil run` test gives the same bundle
# with --fast-forward=off, where QEMU runs every instruction itself.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/ffwd_forms.yaml IMAGE ${IMAGES}/ffwd_forms.elf NAME emulator.ffwd_forms)
add_test(NAME ffwd.skips_polling_loops
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/ffwd_share.py ${HIL} ${TEST_OUT}/ffwd_share
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/ffwd_forms.yaml ${IMAGES}/ffwd_forms.elf 0.9
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/hal_poll.yaml ${IMAGES}/hal_poll.elf 0.9
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/hal_delay.yaml ${IMAGES}/hal_delay.elf 0.9
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/i2c_poll.yaml ${IMAGES}/i2c_poll.elf 0.7
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/poll_idle_gpio.yaml ${IMAGES}/poll_idle_gpio.elf 0.9
          ${CMAKE_CURRENT_SOURCE_DIR}/emulator/poll_idle_usb.yaml ${IMAGES}/poll_idle_usb.elf 0.9)
set_tests_properties(ffwd.skips_polling_loops PROPERTIES LABELS emulator TIMEOUT 300)
add_test(NAME ffwd.bundles_identical_on_and_off
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_bundles.py switch ${CMAKE_BINARY_DIR} ${TEST_OUT}/ffwd_switch
          --hil-arg=--fast-forward=off)
set_tests_properties(ffwd.bundles_identical_on_and_off PROPERTIES LABELS "emulator;harness" TIMEOUT 3600)

# The comparators (RM0091 15): thresholds with hysteresis against the DAC, EXTI 21, tD on TIM2 IC4.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/comp.yaml IMAGE ${IMAGES}/comp.elf NAME emulator.comp)
# I2C1 as a slave (RM0091 26.4.8) towards the bench's bus master, with clock stretching.
hil_add_case(${CMAKE_CURRENT_SOURCE_DIR}/emulator/i2c_slave.yaml IMAGE ${IMAGES}/i2c_slave.elf NAME emulator.i2c_slave)
# An image without a control loop (issue 17 item 5): no deadline metrics and the summary says
# why, unless its case asks for them (a deadline.* criterion: then every period is missed).
add_test(NAME emulator.no_loop_deadline_not_judged
  COMMAND ${HIL} run ${CMAKE_CURRENT_SOURCE_DIR}/emulator/uart_timing.yaml --image ${IMAGES}/uart_timing.elf --out ${TEST_OUT}/no_loop)
set_tests_properties(emulator.no_loop_deadline_not_judged PROPERTIES LABELS emulator
  PASS_REGULAR_EXPRESSION "deadline +not judged: no control loop seen" FAIL_REGULAR_EXPRESSION "deadline\\.missed_periods")
add_test(NAME emulator.no_loop_deadline_asked
  COMMAND ${HIL} run ${CMAKE_CURRENT_SOURCE_DIR}/emulator/no_loop_deadline.yaml --image ${IMAGES}/uart_timing.elf --out ${TEST_OUT}/no_loop_asked)
set_tests_properties(emulator.no_loop_deadline_asked PROPERTIES LABELS emulator
  PASS_REGULAR_EXPRESSION "deadline\\.missed_periods +10\n(.|\n)*no_loop_deadline: PASS")

# Time after every clock change (issue 14): SysTick, TIM2, USART1 and a HAL-style tick on
# each clock of the walk, checked against the virtual time of the bundle's USART1 bytes.
add_test(NAME emulator.clock_walk
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/clock_walk.py ${HIL} ${CMAKE_CURRENT_SOURCE_DIR}/emulator/clock_walk.yaml
          ${IMAGES}/clock_walk.elf ${TEST_OUT}/clock_walk)
set_tests_properties(emulator.clock_walk PROPERTIES LABELS emulator TIMEOUT 600)

# The rest of issue 14 item 1 on the same walk: DMA pacing to USART1 (within and across a
# switch), I2C1 SCL from HSI and SYSCLK, USART2 from PCLK, SYSCLK and HSI, WWDG (and across
# a PPRE change), and the IWDG's LSI timeout, which must not follow SYSCLK.
add_test(NAME emulator.clock_walk2
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/clock_walk2.py ${HIL} ${CMAKE_CURRENT_SOURCE_DIR}/emulator/clock_walk2.yaml
          ${IMAGES}/clock_walk2.elf ${TEST_OUT}/clock_walk2)
set_tests_properties(emulator.clock_walk2 PROPERTIES LABELS emulator TIMEOUT 600)

# The verdict contract: a criterion that cannot hold fails with exit 1 and names itself.
add_test(NAME harness.failing_criterion_exits_1
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/impossible_rise.yaml;--out;${TEST_OUT}/impossible_rise"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL rise_time_s = [0-9.]+, limit <= 0.01"
          -DEXPECT_FILE=${TEST_OUT}/impossible_rise/junit.xml -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.unknown_key_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/unknown_key.yaml;--out;${TEST_OUT}/unknown_key"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=unknown_key.yaml:4: unknown key 'refrence'" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.out_of_range_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/out_of_range.yaml;--out;${TEST_OUT}/out_of_range"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=out_of_range.yaml:4: 'inertia_kg_m2' = -3 is out of range" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.truncated_elf_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/short_step.yaml;--image;${CMAKE_CURRENT_SOURCE_DIR}/cases/truncated.elf;--out;${TEST_OUT}/truncated"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=bad image: .*truncated.elf: segment 0 data .* truncated ELF"
          -DEXPECT_FILE=${TEST_OUT}/truncated/verdict.json -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.fault_without_value_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/fault_without_value.yaml;--out;${TEST_OUT}/fault_without_value"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=fault_without_value.yaml:5: 'weak_motor' needs 'value' \\[fraction\\]" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
# Pin criteria (pin_criteria.hpp): one that cannot hold fails and names itself; an unknown pin is refused.
add_test(NAME harness.pin_criterion_fails
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/pins_wrong.yaml;--image;${IMAGES}/pins.elf;--out;${TEST_OUT}/pins_wrong"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL pins.ld3_red.toggle_interval_ms.max = 100, limit <= 50" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.pin_unknown_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/pin_unknown.yaml;--out;${TEST_OUT}/pin_unknown"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=pin_unknown.yaml:7: 'ld9_purple' is neither a pin \\(PA0-PF15\\) nor a pin the board stm32f072b-disco names" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.pin_criterion_fails harness.pin_unknown_exits_2 PROPERTIES LABELS harness)
set_tests_properties(harness.failing_criterion_exits_1 harness.unknown_key_exits_2 harness.out_of_range_exits_2 harness.fault_without_value_exits_2
  harness.truncated_elf_exits_2 PROPERTIES LABELS harness)

# The command line: `hil ARGS...` exits EXIT with output matching REGEX; no emulator runs.
function(hil_cli_test name exit regex)
  set(command_line ${HIL} ${ARGN})
  add_test(NAME harness.cli_${name}
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${command_line}" -DEXPECT_EXIT=${exit} "-DEXPECT_REGEX=${regex}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  set_tests_properties(harness.cli_${name} PROPERTIES LABELS harness)
endfunction()
# Each command's help exits 0; an unknown option exits 64 and is named; `hil --help` lists
# every command, one line each, and the exit status.
set(hil_commands run suite gate merge sweep search tune report export schema boards board-header faults identify gamma-plot
    evaluate help)
set(listing "commands:")
foreach(cmd ${hil_commands})
  hil_cli_test(${cmd}_help 0 "^usage: hil ${cmd} " ${cmd} --help)
  hil_cli_test(${cmd}_unknown_option 64 "^hil ${cmd}: unknown option --no-such-option\n" ${cmd} --no-such-option)
  string(APPEND listing "\n  ${cmd}  +[^\n]+")
endforeach()
hil_cli_test(lists_every_command 0 "${listing}\n\nexit status: 0 every criterion passed" --help)
hil_cli_test(help_shows_a_command 0 "^usage: hil gate .*--allow-unsealed.*Runs every case under DIR on IMAGE" help gate)
hil_cli_test(no_command_exits_64 64 "^usage: hil .*commands:")
hil_cli_test(unknown_command_exits_64 64 "^hil: unknown command 'bogus'" bogus)
hil_cli_test(version 0 "^hil 0.1 \\(hilbench\\)" --version)
# Every check the options make is a usage error that names the option.
set(no_case ${CMAKE_CURRENT_SOURCE_DIR}/cases/short_step.yaml)
hil_cli_test(instruction_ns_is_checked 64 "^hil run: --instruction-ns: 48 not in {32, 64, 128, 256}" run ${no_case} --instruction-ns 48)
hil_cli_test(gdb_port_is_checked 64 "^hil run: --gdb: 80 not in 1024..65535" run ${no_case} --gdb 80)
hil_cli_test(param_is_name_value 64 "^hil run: --param: kd is not NAME=VALUE" run ${no_case} --param kd)
hil_cli_test(param_is_in_range 64 "^hil run: --param: kd=1e9: value out of its range" run ${no_case} --param kd=1e9)
hil_cli_test(board_is_a_name_or_file 64 "^hil run: --board: no/such.yaml is neither a board name" run ${no_case} --board no/such.yaml)
hil_cli_test(jobs_is_checked 64 "^hil suite: --jobs: 65 not in 1..64" suite ${CMAKE_SOURCE_DIR}/cases --jobs 65)
hil_cli_test(shard_is_checked 64 "^hil gate: --shard: 3/2 is not i/n with 1 <= i <= n <= 10000"
             gate image.elf --suite ${CMAKE_SOURCE_DIR}/cases --shard 3/2)
hil_cli_test(suite_is_a_folder 64 "^hil suite: DIR: no/such is not a folder of cases" suite no/such)
hil_cli_test(gate_needs_an_image 64 "^hil gate: IMAGE is required" gate --suite ${CMAKE_SOURCE_DIR}/cases)
hil_cli_test(range_is_ordered 64 "^hil search: --range: 0.2 0.02: LO must be below HI"
             search ${no_case} --param kd --metric overshoot_pct --target 5 --range 0.2 0.02)
# Case matrices (issue 20 item 2): a matrix case runs by instance, a bad matrix names its line.
set(campaigns ${CMAKE_CURRENT_SOURCE_DIR}/campaign)
hil_cli_test(matrix_needs_an_instance 64 "^hil run: [^\n]*gyro_absent_matrix.yaml:21: a matrix of 12 instances: --instance K"
             run ${campaigns}/small/gyro_absent_matrix.yaml)
hil_cli_test(instance_needs_a_matrix 64 "^hil run: [^\n]*short_step.yaml has no matrix" run ${no_case} --instance 0)
hil_cli_test(matrix_path_must_exist 2 "bad case: [^\n]*unknown_path.yaml:7: matrix path 'faults.0..start_s': the case has no list 'faults'"
             run ${campaigns}/bad/unknown_path.yaml --instance 0)
hil_cli_test(suite_refuses_a_bad_matrix 2 "^hil suite: [^\n]*unknown_path.yaml:7: matrix path" suite ${campaigns}/bad)

# An unmodelled access names its address and the guest PC of the instruction.
add_test(NAME emulator.unmodelled_access_names_pc
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/emulator/unmodelled_access.yaml;--image;${IMAGES}/unmodelled_access.elf;--out;${TEST_OUT}/unmodelled_pc"
          -DEXPECT_EXIT=0 "-DEXPECT_REGEX=guest error: addr 0x40000428 pc 0x080[0-9A-F]+: TIM3 written with its RCC clock disabled. ignored \\(write 0x00000007, size 4\\).*PASS unmodelled_accesses = 1,.*PASS guest_errors = 1,.*PASS event log matches /unmodelled addr 0x40006C00 pc"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(emulator.unmodelled_access_names_pc PROPERTIES LABELS emulator)

# 5 s of polling an unmodelled register (18.7 million accesses): events.tsv and qemu.log stay
# a few lines long, nothing is capped (issue 14 item 3).
add_test(NAME emulator.poll_unmodelled_logs_bounded
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/emulator/poll_unmodelled.yaml;--image;${IMAGES}/poll_unmodelled.elf;--out;${TEST_OUT}/poll_unmodelled_logs;--quiet"
          -DOUT=${TEST_OUT}/poll_unmodelled_logs "-DFILES=events.tsv;qemu.log" -DMAX_BYTES=4096
          -P ${CMAKE_CURRENT_SOURCE_DIR}/bounded_logs.cmake)
set_tests_properties(emulator.poll_unmodelled_logs_bounded PROPERTIES LABELS emulator TIMEOUT 120)

# A locked-up core is a harness error that says so, not a hang or a pass.
add_test(NAME emulator.lockup_is_a_harness_error
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/emulator/lockup.yaml;--image;${IMAGES}/lockup.elf;--out;${TEST_OUT}/lockup"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=[Ll]ockup" -DEXPECT_FILE=${TEST_OUT}/lockup/verdict.json
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(emulator.lockup_is_a_harness_error PROPERTIES LABELS emulator TIMEOUT 120)

# Identification (Fig. 1): the fitted model matches the one the rig preset implies.
add_test(NAME paper.identification_matches_rig
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/paper/fig1_identification.yaml
          -DOUT=${TEST_OUT}/identification -P ${CMAKE_CURRENT_SOURCE_DIR}/identify.cmake)
set_tests_properties(paper.identification_matches_rig PROPERTIES LABELS "paper;identification")

# Determinism: same firmware + same case = byte-identical trace.
add_test(NAME determinism.fig7_cnf
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml -DOUT=${TEST_OUT}/determinism
          -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(determinism.fig7_cnf PROPERTIES LABELS determinism TIMEOUT 600)
add_test(NAME determinism.fig7_cnf_relocated  # another board: other timer, bus and USART models in the loop
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml -DOUT=${TEST_OUT}/determinism_relocated
          "-DEXTRA=--board;relocated;--image;${CMAKE_BINARY_DIR}/firmware-relocated/flight.elf" -DUART=uart2_tx.tsv
          -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(determinism.fig7_cnf_relocated PROPERTIES LABELS "determinism;board" TIMEOUT 600)
add_test(NAME determinism.gpio_inputs  # the case's pin signals, button and USART2 bytes: the same edges every run
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/emulator/gpio_inputs.yaml -DOUT=${TEST_OUT}/determinism_inputs
          "-DEXTRA=--image;${IMAGES}/gpio_inputs.elf" -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(determinism.gpio_inputs PROPERTIES LABELS "determinism;emulator" TIMEOUT 120)
add_test(NAME determinism.lowpower  # Stop, Standby and sleep-on-exit: the same wake-ups, reset and bytes every run
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/emulator/lowpower.yaml -DOUT=${TEST_OUT}/determinism_lowpower
          "-DEXTRA=--image;${IMAGES}/lowpower.elf" -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(determinism.lowpower PROPERTIES LABELS "determinism;emulator" TIMEOUT 120)

# Boards as data (issue 15): each board's image, built from the one firmware source with the
# board file's header, passes the paper's cases on that board; an image built for another
# board fails there (the bench wires what the board file says, not what the image expects);
# a case naming a board or a fault its board cannot take is a harness error naming the line.
foreach(board stm32f072b-disco relocated)
  add_test(NAME board.${board}.paper_cases_pass
    COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${CMAKE_BINARY_DIR}/firmware-${board}/flight.elf;--suite;${CMAKE_SOURCE_DIR}/cases/paper;--board;${board};--out;${TEST_OUT}/board_${board};--jobs;1"
            -DEXPECT_EXIT=0 "-DEXPECT_REGEX=GATE: RELEASABLE: 12 of 12 cases passed" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
endforeach()
# The DShot300 board's image (timer + DMA) on the paper cases, on its board.
add_test(NAME board.paper-rig-dshot.paper_cases_pass
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${CMAKE_BINARY_DIR}/firmware-paper-rig-dshot/flight.elf;--suite;${CMAKE_SOURCE_DIR}/cases/paper;--board;paper-rig-dshot;--out;${TEST_OUT}/board_paper-rig-dshot;--jobs;1"
          -DEXPECT_EXIT=0 "-DEXPECT_REGEX=GATE: RELEASABLE: 12 of 12 cases passed" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(board.paper-rig-dshot.paper_cases_pass PROPERTIES LABELS "board;esc" TIMEOUT 600)
# ... and the PWM image on the DShot board: its ESCs take no frame, the motors never run.
add_test(NAME board.pwm_image_fails_on_dshot_board
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/fig7_cnf_dshot.yaml;--out;${TEST_OUT}/board_pwm_on_dshot"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL esc.frames = 0" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(board.pwm_image_fails_on_dshot_board PROPERTIES LABELS "board;esc")
add_test(NAME board.paper_rig_image_fails_on_relocated
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml;--board;relocated;--out;${TEST_OUT}/board_wrong_image"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=fig7_cnf: FAIL" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME board.fault_off_board_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_SOURCE_DIR}/cases/fault/crystal_failure.yaml;--board;stm32f072b-disco;--out;${TEST_OUT}/board_fault_off"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=crystal_failure.yaml:[0-9]+: there is no crystal on board stm32f072b-disco" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME board.unknown_board_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/unknown_board.yaml;--out;${TEST_OUT}/board_unknown"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=unknown_board.yaml:3: unknown board 'paper-rig2' \\(known: paper-rig, paper-rig-dshot, paper-rig-rc-sbus, relocated, stm32f072b-disco" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(board.stm32f072b-disco.paper_cases_pass board.relocated.paper_cases_pass board.paper_rig_image_fails_on_relocated
  board.fault_off_board_exits_2 board.unknown_board_exits_2 PROPERTIES LABELS board)

# The release gate: the flight image passes the firmware suite (exit 0, the report names
# its SHA-256); a wrong image fails it (exit 1); a broken image is a harness error (exit 2).
set(FLIGHT ${CMAKE_BINARY_DIR}/firmware/flight.elf)
add_test(NAME gate.flight_image_is_releasable
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${FLIGHT};--suite;${CMAKE_SOURCE_DIR}/cases/firmware;--out;${TEST_OUT}/gate_pass;--jobs;2"
          -DEXPECT_EXIT=0 "-DEXPECT_REGEX=GATE: RELEASABLE: 3 of 3 cases passed"
          -DEXPECT_FILE=${TEST_OUT}/gate_pass/gate.md -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME gate.wrong_image_is_not_releasable
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${IMAGES}/systick_wfi.elf;--suite;${CMAKE_SOURCE_DIR}/cases/firmware;--out;${TEST_OUT}/gate_fail;--jobs;2"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=GATE: NOT RELEASABLE: 0 of 3 cases passed"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME gate.broken_image_is_a_harness_error
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${CMAKE_CURRENT_SOURCE_DIR}/cases/truncated.elf;--suite;${CMAKE_SOURCE_DIR}/cases/firmware;--out;${TEST_OUT}/gate_error"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=truncated ELF.*NOT RELEASABLE \\(harness error\\)"
          -DEXPECT_FILE=${TEST_OUT}/gate_error/gate.json -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
# Sharding: two shards of the firmware suite, merged, cover every case once.
add_test(NAME gate.shards_merge_to_the_whole_suite
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DSUITE=${CMAKE_SOURCE_DIR}/cases/firmware -DOUT=${TEST_OUT}/shards
          -P ${CMAKE_CURRENT_SOURCE_DIR}/shards.cmake)
set_tests_properties(gate.flight_image_is_releasable gate.wrong_image_is_not_releasable
  gate.broken_image_is_a_harness_error gate.shards_merge_to_the_whole_suite PROPERTIES LABELS "gate;harness")

# Timing under a slower chip: the headline case holds its deadline down to 128 ns per
# instruction (12 MHz equivalent) and misses it at 256 ns.
add_test(NAME timing.sweep_finds_the_slowest_cpu
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};sweep;${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml;--out;${TEST_OUT}/sweep"
          -DEXPECT_EXIT=0 "-DEXPECT_REGEX=256 ns .*deadline missed.*slowest setting that holds the deadline: 128 ns"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(timing.sweep_finds_the_slowest_cpu PROPERTIES LABELS timing)

# hil run --gdb: gdb-multiarch attaches on 127.0.0.1 and breaks in the real image.
add_test(NAME harness.gdb_attaches_on_loopback
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gdb_attach.sh ${HIL} ${CMAKE_SOURCE_DIR}/cases/firmware/motors_off.yaml
          ${FLIGHT} ${TEST_OUT}/gdb_attach 47321)
set_tests_properties(harness.gdb_attaches_on_loopback PROPERTIES LABELS harness TIMEOUT 120)

# hil export: the VCD decodes back to the UART bytes, the PWM is 400 Hz, the Perfetto
# trace holds every control period with the bench's latency.
add_test(NAME harness.export_vcd_and_perfetto
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/fault/hardfault_bus_error.yaml
          -DOUT=${TEST_OUT}/export -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/check_export.py -P ${CMAKE_CURRENT_SOURCE_DIR}/export.cmake)
set_tests_properties(harness.export_vcd_and_perfetto PROPERTIES LABELS harness)

# The reproduction page of Fig. 7 (CNF against the PD settings) and of the observer:
# hil report over the bundles the paper cases wrote (ctest -L paper builds it).
set(paper_cases fig7_cnf fig7_pd_kd002 fig7_pd_kd009 fig7_pd_kd0033 dob_torque_step_on dob_torque_step_off
  fig3_doublet_observer_off fig4_doublet_observer_on)
set(paper_bundles "")
foreach(c ${paper_cases})
  set_tests_properties(case.${c} PROPERTIES FIXTURES_SETUP paper_bundles)
  list(APPEND paper_bundles ${TEST_OUT}/case.${c})
endforeach()
add_test(NAME paper.gamma_plot COMMAND ${HIL} gamma-plot ${TEST_OUT}/paper/fig5_6_gamma.svg)
set_tests_properties(paper.gamma_plot PROPERTIES LABELS paper FIXTURES_SETUP paper_bundles)
set(paper_attachments ${TEST_OUT}/case.fig1_identification/identified_fit.svg ${TEST_OUT}/case.fig3_doublet_observer_off/model_fit.svg
    ${TEST_OUT}/case.fig4_doublet_observer_on/model_fit.svg ${TEST_OUT}/paper/fig5_6_gamma.svg
    ${TEST_OUT}/fig8/fig8.txt ${TEST_OUT}/tuning/tuning.md)
add_test(NAME paper.reproduction_page
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DOUT=${TEST_OUT}/paper/reproduction.html "-DTITLE=hilbench: the paper reproduced"
          "-DBUNDLES=${paper_bundles}" "-DATTACH=${paper_attachments}" -P ${CMAKE_CURRENT_SOURCE_DIR}/report.cmake)
set_tests_properties(paper.reproduction_page PROPERTIES LABELS paper FIXTURES_REQUIRED "paper_bundles;paper_studies;ident_bundles")
add_test(NAME paper.fig8_equal_overshoot_pd
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCNF_BUNDLE=${TEST_OUT}/case.fig7_cnf
          -DPD_CASE=${CMAKE_SOURCE_DIR}/cases/paper/fig7_pd_kd0033.yaml -DOUT=${TEST_OUT}/fig8 -P ${CMAKE_CURRENT_SOURCE_DIR}/fig8.cmake)
set_tests_properties(paper.fig8_equal_overshoot_pd PROPERTIES LABELS paper FIXTURES_REQUIRED paper_bundles)

# hil tune: its options parsed and checked (no emulator), and a small real case tuned twice
# (--jobs 2, --jobs 1): identical evaluations.csv, the best beats the start.
find_package(Threads REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
add_executable(tune_unit_tests tune_options_test.cpp ${CMAKE_SOURCE_DIR}/harness/src/cli_tune.cpp
  ${CMAKE_SOURCE_DIR}/harness/src/cli_options.cpp)
target_link_libraries(tune_unit_tests PRIVATE hil_core CLI11::CLI11 PkgConfig::NLOPT Threads::Threads GTest::gtest_main)
gtest_discover_tests(tune_unit_tests TEST_PREFIX tune. PROPERTIES LABELS "unit;harness")
add_test(NAME harness.tune_small_case
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/tune_step.yaml -DOUT=${TEST_OUT}/tune_small_case
          -P ${CMAKE_CURRENT_SOURCE_DIR}/tune_case.cmake)
set_tests_properties(harness.tune_small_case PROPERTIES LABELS harness TIMEOUT 900)
add_test(NAME harness.tune_failed_runs_are_infeasible
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};tune;${CMAKE_CURRENT_SOURCE_DIR}/tune_bad_image.yaml;--vary;kp=0..1;--minimize;settling_time_s;--evaluations;3;--starts;1;--out;${TEST_OUT}/tune_bad_image"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=\\[3/3\\] start 0 #2 .*harness error.*every run failed \\(harness error\\)"
          -DEXPECT_FILE=${TEST_OUT}/tune_bad_image/evaluations.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.tune_failed_runs_are_infeasible PROPERTIES LABELS harness)

# Fuzz targets (image loader, case parser, bundle reader, merge's shard reader) over their seed corpus and deterministic
# mutants of it; tests/fuzz/run.sh runs the same targets under libFuzzer for a set time.
add_executable(fuzz_replay fuzz/replay_main.cpp fuzz/fuzz_targets.cpp)
target_link_libraries(fuzz_replay PRIVATE hil_core)
target_compile_definitions(fuzz_replay PRIVATE HIL_RIGS_DIR="${CMAKE_SOURCE_DIR}/cases/rigs")
foreach(t image case bundle merge)
  add_test(NAME fuzz.${t}_corpus COMMAND fuzz_replay ${t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t})
  set_tests_properties(fuzz.${t}_corpus PROPERTIES LABELS "harness;fuzz" TIMEOUT 300)
endforeach()

# The tuning study (E7, Fig. 8) on the rig and on the paper's model (7), by hil tune: the
# CNF's five gains and the PD's two searched for the fastest settling at overshoot <= 5 %;
# writes test-out/tuning/tuning.md; fails if the tuned CNF does not settle faster than the
# printed one (E7); the paper's claim is reported there either way.
add_test(NAME paper.tuning_study
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/tuning_study.py ${HIL} ${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml
          ${CMAKE_SOURCE_DIR}/cases/paper/fig7_pd_kd0033.yaml ${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf_model7.yaml
          ${CMAKE_SOURCE_DIR}/cases/paper/fig7_pd_model7.yaml ${TEST_OUT}/tuning)
set_tests_properties(paper.tuning_study PROPERTIES LABELS paper TIMEOUT 1200)
set_tests_properties(case.fig1_identification case.fig1_validation PROPERTIES FIXTURES_SETUP ident_bundles)
add_test(NAME paper.identification_validates
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DFIT_BUNDLE=${TEST_OUT}/case.fig1_identification
          -DVALIDATION_BUNDLE=${TEST_OUT}/case.fig1_validation -DOUT=${TEST_OUT}/identify_validate
          -P ${CMAKE_CURRENT_SOURCE_DIR}/identify_validate.cmake)
set_tests_properties(paper.identification_validates PROPERTIES LABELS "paper;identification" FIXTURES_REQUIRED ident_bundles)
set_tests_properties(paper.fig8_equal_overshoot_pd paper.tuning_study paper.identification_validates
  PROPERTIES FIXTURES_SETUP paper_studies)
add_test(NAME harness.console_window_is_respected
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/console_window_miss.yaml;--image;${IMAGES}/hal_poll.elf;--out;${TEST_OUT}/console_window"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL console \\(USART1\\) does not satisfy: matches /PASS hal_poll_200_reads/ between 0 s and 0.5 s"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.console_window_is_respected PROPERTIES LABELS harness)
add_test(NAME harness.events_criterion_fails_on_a_forbidden_line
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/events_never_hit.yaml;--image;${IMAGES}/i2c_nack.elf;--out;${TEST_OUT}/events_never_hit"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL event log does not satisfy: never /i2c I2C1 addr 0x50 W NACK/"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.events_criterion_fails_on_a_forbidden_line PROPERTIES LABELS harness)
add_test(NAME harness.schema_doc_is_current
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DDOC=${CMAKE_SOURCE_DIR}/docs/CASES.md -P ${CMAKE_CURRENT_SOURCE_DIR}/schema.cmake)
set_tests_properties(harness.schema_doc_is_current PROPERTIES LABELS harness)
add_test(NAME harness.board_schema_doc_is_current
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DARGS=--boards -DDOC=${CMAKE_SOURCE_DIR}/docs/BOARDS.md -P ${CMAKE_CURRENT_SOURCE_DIR}/schema.cmake)
set_tests_properties(harness.board_schema_doc_is_current PROPERTIES LABELS harness)
# A firmware that never configures its clock and floods the link: every case gets a
# clear verdict in bounded time and the gate refuses it.
add_test(NAME gate.flooding_unclocked_image_is_refused
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${IMAGES}/link_flood.elf;--suite;${CMAKE_SOURCE_DIR}/cases/firmware;--out;${TEST_OUT}/gate_flood;--jobs;2"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=GATE: NOT RELEASABLE: 0 of 3 cases passed"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(gate.flooding_unclocked_image_is_refused PROPERTIES LABELS "gate;harness" TIMEOUT 300)
# The page renders: headless Chromium screenshots it and the plots' colours are there.
set_tests_properties(paper.reproduction_page PROPERTIES FIXTURES_SETUP reproduction_html)
add_test(NAME paper.reproduction_page_renders
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/render_report.py ${TEST_OUT}/paper/reproduction.html ${TEST_OUT}/paper/reproduction.png)
set_tests_properties(paper.reproduction_page_renders PROPERTIES LABELS paper FIXTURES_REQUIRED reproduction_html TIMEOUT 300)
# Deep nesting and huge scalars in a case are clear errors (exit 2), not crashes.
add_test(NAME harness.deep_nesting_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/deep_nesting.yaml;--out;${TEST_OUT}/deep_nesting"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=deep_nesting.yaml" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
add_test(NAME harness.huge_scalar_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/huge_scalar.yaml;--out;${TEST_OUT}/huge_scalar"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=huge_scalar.yaml:4: 'description' is longer than 4096 characters" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.deep_nesting_exits_2 harness.huge_scalar_exits_2 PROPERTIES LABELS harness)
# An image with data outside flash and SRAM is refused by address.
add_test(NAME harness.image_outside_flash_exits_2
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/cases/short_step.yaml;--image;${CMAKE_CURRENT_SOURCE_DIR}/cases/outside_flash.hex;--out;${TEST_OUT}/outside_flash"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=outside_flash.hex: .* at 0x09000000 lies outside flash" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.image_outside_flash_exits_2 PROPERTIES LABELS harness)
# The hostile-input corpus (issue 13): every attack a case, image, bundle or shard folder
# has been seen to try, each with the outcome it must have (tests/hostile/hostile.py).
add_test(NAME harness.hostile_inputs_fail_closed
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile/hostile.py ${HIL} ${TEST_OUT}/hostile)
set_tests_properties(harness.hostile_inputs_fail_closed PROPERTIES LABELS "harness;hostile" TIMEOUT 600)

# Firmware coverage (issue 19): the TCG plugin leaves a run byte-identical, on the headline
# case and on a test image; counts on the probe image match its source; lcov parses the
# tracefiles; the coverage criteria name what is uncovered; the gate fails on a coverage limit.
add_test(NAME coverage.bundle_identical_fig7_cnf
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_SOURCE_DIR}/cases/paper/fig7_cnf.yaml -DOUT=${TEST_OUT}/coverage_identical_fig7
          -P ${CMAKE_CURRENT_SOURCE_DIR}/coverage_identical.cmake)
set_tests_properties(coverage.bundle_identical_fig7_cnf PROPERTIES LABELS "coverage;determinism" TIMEOUT 600)
add_test(NAME coverage.bundle_identical_gpio_inputs
  COMMAND ${CMAKE_COMMAND} -DHIL=${HIL} -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/emulator/gpio_inputs.yaml -DOUT=${TEST_OUT}/coverage_identical_inputs
          "-DEXTRA=--image;${IMAGES}/gpio_inputs.elf" -P ${CMAKE_CURRENT_SOURCE_DIR}/coverage_identical.cmake)
set_tests_properties(coverage.bundle_identical_gpio_inputs PROPERTIES LABELS "coverage;determinism" TIMEOUT 300)
add_test(NAME coverage.counts_match_the_source
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage_check.py ${HIL} ${CMAKE_CURRENT_SOURCE_DIR}/emulator/coverage_probe.yaml
          ${IMAGES}/coverage_probe.elf ${CMAKE_CURRENT_SOURCE_DIR}/firmware/coverage_probe.c ${TEST_OUT}/coverage_check)
set_tests_properties(coverage.counts_match_the_source PROPERTIES LABELS coverage TIMEOUT 120)
# The profile's call paths, worst activation and per-path stack depth against the probe's source
# and the SP it prints itself.
add_test(NAME coverage.profile_call_paths
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/profile_check.py ${HIL} ${CMAKE_CURRENT_SOURCE_DIR}/emulator/profile_probe.yaml
          ${IMAGES}/profile_probe.elf ${TEST_OUT}/profile_check)
set_tests_properties(coverage.profile_call_paths PROPERTIES LABELS coverage TIMEOUT 120)
# Across a HardFault and the reset it ends in: the period cut short is abandoned, not judged.
add_test(NAME coverage.profile_across_a_reset
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/profile_reset_check.py ${HIL} ${CMAKE_SOURCE_DIR}/cases/fault/hardfault_bus_error.yaml
          ${TEST_OUT}/profile_reset)
set_tests_properties(coverage.profile_across_a_reset PROPERTIES LABELS coverage TIMEOUT 120)
add_test(NAME coverage.probe_names_the_uncovered
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/emulator/coverage_probe.yaml;--image;${IMAGES}/coverage_probe.elf;--out;${TEST_OUT}/coverage_probe"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL coverage of function main: branches [0-9.]+ % .*coverage_probe.c:[0-9]+: branch (always|never) taken.*FAIL coverage of function never_called: lines 0.0 % .*coverage_probe.c: lines [0-9, -]+ never executed.*PASS coverage of function counted: lines 100.0 %"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(coverage.probe_names_the_uncovered PROPERTIES LABELS coverage TIMEOUT 120)
add_test(NAME coverage.gate_fails_on_a_coverage_limit
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage_gate.py ${HIL} ${FLIGHT} ${CMAKE_SOURCE_DIR}/cases/firmware
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/coverage_gate.yaml ${TEST_OUT}/coverage_gate)
set_tests_properties(coverage.gate_fails_on_a_coverage_limit PROPERTIES LABELS "coverage;gate" TIMEOUT 900)
# Coverage across shards (issue 19): two gate shards merged give the unsharded gate's coverage
# files and criteria, checked against lcov -a and the cases' own counts; bad shard folders refused.
add_test(NAME coverage.shards_match_unsharded
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/coverage_shards.py ${HIL} ${FLIGHT} ${CMAKE_SOURCE_DIR}/cases/firmware
          ${CMAKE_CURRENT_SOURCE_DIR}/cases/coverage_gate.yaml ${TEST_OUT}/coverage_shards)
set_tests_properties(coverage.shards_match_unsharded PROPERTIES LABELS "coverage;gate;harness" TIMEOUT 900)
add_test(NAME coverage.needs_an_elf
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};run;${CMAKE_CURRENT_SOURCE_DIR}/emulator/coverage_probe.yaml;--image;${CMAKE_BINARY_DIR}/firmware/flight.bin;--out;${TEST_OUT}/coverage_bin"
          -DEXPECT_EXIT=2 "-DEXPECT_REGEX=coverage needs the ELF image .*not bin" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(coverage.needs_an_elf PROPERTIES LABELS coverage)

# Campaigns (issue 20 items 3-4): a small campaign's statistics byte-identical unsharded and
# from 3 merged shards, and equal to nearest-rank percentiles computed apart from the bench;
# a failed instance written out reproduces its run alone.
add_test(NAME harness.campaign_shards_match_unsharded
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.py shards --hil ${HIL} --cases ${campaigns}/small --out ${TEST_OUT}/campaign_shards)
add_test(NAME harness.campaign_failed_instance_reproduces
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_check.py failed --hil ${HIL} --cases ${campaigns}/fails --out ${TEST_OUT}/campaign_failed)
set_tests_properties(harness.campaign_shards_match_unsharded harness.campaign_failed_instance_reproduces PROPERTIES LABELS "harness;campaign" TIMEOUT 600)
# The gate judges a matrix case by its campaign criteria: half the instances passing fails it.
add_test(NAME harness.campaign_fails_the_gate
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=${HIL};gate;${FLIGHT};--suite;${campaigns}/fails;--out;${TEST_OUT}/campaign_gate;--jobs;2"
          -DEXPECT_EXIT=1 "-DEXPECT_REGEX=FAIL pass_fraction = 0.5, limit >= 1.*GATE: NOT RELEASABLE: 1 of 2 cases passed"
          -DEXPECT_FILE=${TEST_OUT}/campaign_gate/failed_instances/stuck_matrix@0.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
set_tests_properties(harness.campaign_fails_the_gate PROPERTIES LABELS "harness;campaign" TIMEOUT 300)

# A refactor leaves every bundle byte-identical (issue 16 item 8). compare_bundles.py records
# every `hil run` test of this build (bundle, exit code, output) and compares two recordings,
# leaving out only the folders' paths, run.json's parent_pid and the wall time. Here: two
# recordings of one case agree, and a changed byte or a missing file is found. With
# -DHIL_BUNDLE_BASELINE=DIR (a recording made before the refactor, `compare_bundles.py record
# BUILD DIR`), bundles.identical_to_baseline records the whole suite again and compares.
add_test(NAME bundles.compare_finds_a_changed_byte
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_bundles.py selftest ${CMAKE_BINARY_DIR} ${TEST_OUT}/compare_bundles)
set_tests_properties(bundles.compare_finds_a_changed_byte PROPERTIES LABELS harness TIMEOUT 600)
if(HIL_BUNDLE_BASELINE)
  add_test(NAME bundles.identical_to_baseline
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_bundles.py check ${HIL_BUNDLE_BASELINE} ${CMAKE_BINARY_DIR} ${TEST_OUT}/bundles_now)
  set_tests_properties(bundles.identical_to_baseline PROPERTIES LABELS harness TIMEOUT 3600 RUN_SERIAL ON)
endif()
