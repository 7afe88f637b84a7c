# SPDX-License-Identifier: MIT
# Register-level models of the STM32F072 and its sensor chips.
add_library(hil_peripherals STATIC
  src/stm32f0_rcc.cpp
  src/stm32f0_flash.cpp
  src/stm32f0_gpio.cpp
  src/stm32f0_i2c.cpp
  src/stm32f0_i2c_slave.cpp
  src/i2c_bench_master.cpp
  src/stm32f0_tim.cpp
  src/stm32f0_tim_input.cpp
  src/stm32f0_usart.cpp
  src/stm32f0_iwdg.cpp
  src/stm32f0_wwdg.cpp
  src/stm32f0_dma.cpp
  src/stm32f0_crc.cpp
  src/stm32f0_adc.cpp
  src/stm32f0_dac.cpp
  src/stm32f0_spi.cpp
  src/stm32f0_syscfg.cpp
  src/stm32f0_exti.cpp
  src/stm32f0_pwr.cpp
  src/stm32f0_rtc.cpp
  src/stm32f0_comp.cpp
  src/stm32f072.cpp
  src/l3gd20.cpp
  src/lsm303dlhc.cpp
  src/st_mems_core.cpp)
target_include_directories(hil_peripherals PUBLIC include)
target_link_libraries(hil_peripherals PUBLIC hil_signals)
