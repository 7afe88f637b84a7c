# SPDX-License-Identifier: MIT
# Register-level test images (not the flight firmware): each checks documented
# behaviour of the emulated chip and reports over USART1 at 115200 baud.
cmake_minimum_required(VERSION 3.20)
project(hilbench_test_images C)
set(CMAKE_EXECUTABLE_SUFFIX .elf)
set(common_flags -Os -g -ffunction-sections -fdata-sections -Wall -Wextra -Werror)
set(link_flags -nostartfiles -Wl,--gc-sections -T${CMAKE_CURRENT_SOURCE_DIR}/test_image.ld --specs=nano.specs --specs=nosys.specs)
foreach(image systick_wfi unmodelled_access lockup spin_irq_off iwdg_reset dma hal_poll link_flood gyro_drdy
              i2c_nack gyro_bdu pwm_ccr uart_timing pll_timer flash_persist css_nmi clock_walk spi_crc clock_walk2
              poll_unmodelled gpio_inputs tim_capture)
  add_executable(${image} ${image}.c testlib.c)
  target_compile_options(${image} PRIVATE ${common_flags})
  target_link_options(${image} PRIVATE ${link_flags})
endforeach()
# The ADC on its calibration values, timed by TIM3.
add_executable(adc adc.c testlib.c)
target_compile_options(adc PRIVATE ${common_flags})
target_link_options(adc PRIVATE ${link_flags})
# USART2 frame formats, half-duplex, CMF and RTOF, timed by TIM3.
add_executable(usart_frames usart_frames.c testlib.c)
target_compile_options(usart_frames PRIVATE ${common_flags})
target_link_options(usart_frames PRIVATE ${link_flags})
# PWR and the RTC on the LSI, timed by TIM3.
add_executable(rtc_pwr rtc_pwr.c testlib.c)
target_compile_options(rtc_pwr PRIVATE ${common_flags})
target_link_options(rtc_pwr PRIVATE ${link_flags})
# ESC protocols at the pins: DShot frames by TIM3's update DMA burst, a OneShot125 pulse on TIM2.
add_executable(esc_frames esc_frames.c testlib.c)
target_compile_options(esc_frames PRIVATE ${common_flags})
target_link_options(esc_frames PRIVATE ${link_flags})
# The comparators against the DAC (RM0091 15).
add_executable(comp comp.c testlib.c)
target_compile_options(comp PRIVATE ${common_flags})
target_link_options(comp PRIVATE ${link_flags})
# I2C1 as a slave at 0x42 towards the bench's master (RM0091 26.4.8).
add_executable(i2c_slave i2c_slave.c testlib.c)
target_compile_options(i2c_slave PRIVATE ${common_flags})
target_link_options(i2c_slave PRIVATE ${link_flags})
# Known call and branch counts for the coverage plugin (hil run --coverage).
add_executable(coverage_probe coverage_probe.c testlib.c)
target_compile_options(coverage_probe PRIVATE ${common_flags})
target_link_options(coverage_probe PRIVATE ${link_flags})
# Stop, Standby and sleep-on-exit (RM0091 5.3), timed by the RTC on the LSI.
add_executable(lowpower lowpower.c testlib.c)
target_compile_options(lowpower PRIVATE ${common_flags})
target_link_options(lowpower PRIVATE ${link_flags})
# The clock walks switch SYSCLK through the shared walk (clocks.c).
foreach(image clock_walk clock_walk2)
  target_sources(${image} PRIVATE clocks.c)
endforeach()

# Cost probes of the speed benchmark (bench/hil_bench.cpp): one image per probe.
foreach(probe 1 2 3 4 5)
  add_executable(cost_probe${probe} cost_probe.c testlib.c)
  target_compile_definitions(cost_probe${probe} PRIVATE PROBE=${probe})
  target_compile_options(cost_probe${probe} PRIVATE ${common_flags})
  target_link_options(cost_probe${probe} PRIVATE ${link_flags})
endforeach()
# Pins as a logic analyser sees them: a GPIO LED, TIM3 PWM, TIM1 complementary outputs with dead time, a debug pin per period.
add_executable(pins pins.c testlib.c)
target_compile_options(pins PRIVATE ${common_flags})
target_link_options(pins PRIVATE ${link_flags})
