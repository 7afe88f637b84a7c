# SPDX-License-Identifier: MIT
# Register-level test images (not the flight firmware): each checks documented
# behaviour of the emulated chip and reports over USART1 at 115200 baud.
cmake_minimum_required(VERSION 3.20)
project(hilbench_test_images C)
set(CMAKE_EXECUTABLE_SUFFIX .elf)
set(common_flags -Os -g -ffunction-sections -fdata-sections -Wall -Wextra -Werror)
set(link_flags -nostartfiles -Wl,--gc-sections -T${CMAKE_CURRENT_SOURCE_DIR}/test_image.ld --specs=nano.specs --specs=nosys.specs)
# test_image(NAME): NAME.elf from NAME.c and the shared start-up and reporting.
function(test_image image)
  add_executable(${image} ${image}.c testlib.c)
  target_compile_options(${image} PRIVATE ${common_flags})
  target_link_options(${image} PRIVATE ${link_flags})
endfunction()
foreach(image systick_wfi unmodelled_access lockup spin_irq_off iwdg_reset dma link_flood gyro_drdy
              i2c_nack gyro_bdu pwm_ccr uart_timing pll_timer flash_persist css_nmi clock_walk spi_crc clock_walk2
              poll_unmodelled gpio_inputs tim_capture)
  test_image(${image})
endforeach()
# Polling loops of many instruction forms for the fast-forward (issue 18).
test_image(ffwd_forms)
# Known call paths, a worst activation and a measured deepest stack for the profile (issue 19).
test_image(profile_probe)
# The ADC on its calibration values, timed by TIM3.
test_image(adc)
# USART2 frame formats, half-duplex, CMF and RTOF, timed by TIM3.
test_image(usart_frames)
# PWR and the RTC on the LSI, timed by TIM3.
test_image(rtc_pwr)
# ESC protocols at the pins: DShot frames by TIM3's update DMA burst, a OneShot125 pulse on TIM2.
test_image(esc_frames)
# The comparators against the DAC (RM0091 15).
test_image(comp)
# I2C1 as a slave at 0x42 towards the bench's master (RM0091 26.4.8).
test_image(i2c_slave)
# Known call and branch counts for the coverage plugin (hil run --coverage).
test_image(coverage_probe)
# Stop, Standby and sleep-on-exit (RM0091 5.3), timed by the RTC on the LSI.
test_image(lowpower)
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
test_image(pins)
# ST HAL's polling idioms (hal_lite.c): the HAL-style image, a SysTick HAL_Delay loop, a
# flag-polling I2C read, and one loop polling a modelled (GPIOC_IDR) and an unmodelled
# (USB_ISTR) register: the speed benchmark's polling rows (issue 18).
foreach(image hal_poll hal_delay i2c_poll)
  test_image(${image})
  target_sources(${image} PRIVATE hal_lite.c)
endforeach()
foreach(polled gpio usb)
  add_executable(poll_idle_${polled} poll_idle.c hal_lite.c testlib.c)
  target_compile_definitions(poll_idle_${polled} PRIVATE POLLED=$<IF:$<STREQUAL:${polled},gpio>,1,2>)
  target_compile_options(poll_idle_${polled} PRIVATE ${common_flags})
  target_link_options(poll_idle_${polled} PRIVATE ${link_flags})
endforeach()
