# STM32F072RB (LQFP64): its pins and their alternate functions, from ST's datasheet DS9826
# (STM32F072x8/xB) table 14 (port A AF0-AF7), table 15 (port B AF0-AF7) and the port C-F tables,
# and the additional (analog) functions of table 13 (pin definitions). Kept as data: the board
# loader (harness) checks every board's pins against it.
#
# Checked against three public machine-readable copies of the same tables (see README.md):
# modm-io/modm-devices devices/stm32/stm32f0-72-8_b.xml, apache/nuttx
# arch/arm/src/stm32f0l0g0/hardware/stm32f07x_pinmap.h and zephyrproject-rtos/hal_stm32
# dts/st/f0/stm32f072r(8-b)tx-pinctrl.dtsi. No AF number disagrees between them; they differ
# only in what they leave out or how they name a signal:
#   - EVENTOUT is listed only by NuttX (modm and Zephyr drop it); its rows here follow NuttX.
#   - modm and Zephyr split TIM2_CH1_ETR into TIM2_CH1 + TIM2_ETR (one AF, one pin function);
#     the datasheet's single name is kept.
#   - modm and Zephyr list USARTx_DE beside USARTx_RTS; the datasheet writes USARTx_RTS only
#     (DE is the RTS pin in RS-485 driver-enable mode), so only RTS is kept.
#   - Zephyr leaves out TSC, CEC, IR_OUT, CRS_SYNC, COMP outputs and ETR inputs (no pinctrl node).
name: stm32f072rb
package: LQFP64
# The blocks a board may wire, and for timers their channel count.
blocks: {i2c1: {}, i2c2: {}, spi1: {}, spi2: {}, usart1: {}, usart2: {}, usart3: {}, usart4: {},
         tim1: {channels: 4}, tim2: {channels: 4}, tim3: {channels: 4}, tim14: {channels: 1},
         tim15: {channels: 2}, tim16: {channels: 1}, tim17: {channels: 1}}
# Pins bonded out in this package, each with {AF number: signal} (a list where one AF carries two signals).
# LQFP64 bonds out PA0-PA15, PB0-PB15, PC0-PC15, PD2, PF0, PF1 (51 I/Os); PD0/PD1/PD3-PD15,
# port E and PF2-PF10 exist only on the 100-pin parts (modm: device-pin "v"; the Zephyr
# r(8-b)tx file lists exactly these 51 pins).
pins:
  # Port A (DS9826 table 14)
  PA0: {1: USART2_CTS, 2: TIM2_CH1_ETR, 3: TSC_G1_IO1, 4: USART4_TX, 7: COMP1_OUT}
  PA1: {0: EVENTOUT, 1: USART2_RTS, 2: TIM2_CH2, 3: TSC_G1_IO2, 4: USART4_RX, 5: TIM15_CH1N}
  PA2: {0: TIM15_CH1, 1: USART2_TX, 2: TIM2_CH3, 3: TSC_G1_IO3, 7: COMP2_OUT}
  PA3: {0: TIM15_CH2, 1: USART2_RX, 2: TIM2_CH4, 3: TSC_G1_IO4}
  PA4: {0: [SPI1_NSS, I2S1_WS], 1: USART2_CK, 3: TSC_G2_IO1, 4: TIM14_CH1}
  PA5: {0: [SPI1_SCK, I2S1_CK], 1: CEC, 2: TIM2_CH1_ETR, 3: TSC_G2_IO2}
  PA6: {0: [SPI1_MISO, I2S1_MCK], 1: TIM3_CH1, 2: TIM1_BKIN, 3: TSC_G2_IO3, 4: USART3_CTS,
        5: TIM16_CH1, 6: EVENTOUT, 7: COMP1_OUT}
  PA7: {0: [SPI1_MOSI, I2S1_SD], 1: TIM3_CH2, 2: TIM1_CH1N, 3: TSC_G2_IO4, 4: TIM14_CH1,
        5: TIM17_CH1, 6: EVENTOUT, 7: COMP2_OUT}
  PA8: {0: MCO, 1: USART1_CK, 2: TIM1_CH1, 3: EVENTOUT, 4: CRS_SYNC}
  PA9: {0: TIM15_BKIN, 1: USART1_TX, 2: TIM1_CH2, 3: TSC_G4_IO1}
  PA10: {0: TIM17_BKIN, 1: USART1_RX, 2: TIM1_CH3, 3: TSC_G4_IO2}
  PA11: {0: EVENTOUT, 1: USART1_CTS, 2: TIM1_CH4, 3: TSC_G4_IO3, 4: CAN_RX, 7: COMP1_OUT}
  PA12: {0: EVENTOUT, 1: USART1_RTS, 2: TIM1_ETR, 3: TSC_G4_IO4, 4: CAN_TX, 7: COMP2_OUT}
  PA13: {0: SWDIO, 1: IR_OUT, 2: USB_NOE}
  PA14: {0: SWCLK, 1: USART2_TX}
  PA15: {0: [SPI1_NSS, I2S1_WS], 1: USART2_RX, 2: TIM2_CH1_ETR, 3: EVENTOUT, 4: USART4_RTS}
  # Port B (DS9826 table 15)
  PB0: {0: EVENTOUT, 1: TIM3_CH3, 2: TIM1_CH2N, 3: TSC_G3_IO2, 4: USART3_CK}
  PB1: {0: TIM14_CH1, 1: TIM3_CH4, 2: TIM1_CH3N, 3: TSC_G3_IO3, 4: USART3_RTS}
  PB2: {3: TSC_G3_IO4}
  PB3: {0: [SPI1_SCK, I2S1_CK], 1: EVENTOUT, 2: TIM2_CH2, 3: TSC_G5_IO1}
  PB4: {0: [SPI1_MISO, I2S1_MCK], 1: TIM3_CH1, 2: EVENTOUT, 3: TSC_G5_IO2, 5: TIM17_BKIN}
  PB5: {0: [SPI1_MOSI, I2S1_SD], 1: TIM3_CH2, 2: TIM16_BKIN, 3: I2C1_SMBA}
  PB6: {0: USART1_TX, 1: I2C1_SCL, 2: TIM16_CH1N, 3: TSC_G5_IO3}
  PB7: {0: USART1_RX, 1: I2C1_SDA, 2: TIM17_CH1N, 3: TSC_G5_IO4, 4: USART4_CTS}
  PB8: {0: CEC, 1: I2C1_SCL, 2: TIM16_CH1, 3: TSC_SYNC, 4: CAN_RX}
  PB9: {0: IR_OUT, 1: I2C1_SDA, 2: TIM17_CH1, 3: EVENTOUT, 4: CAN_TX, 5: [SPI2_NSS, I2S2_WS]}
  PB10: {0: CEC, 1: I2C2_SCL, 2: TIM2_CH3, 3: TSC_SYNC, 4: USART3_TX, 5: [SPI2_SCK, I2S2_CK]}
  PB11: {0: EVENTOUT, 1: I2C2_SDA, 2: TIM2_CH4, 3: TSC_G6_IO1, 4: USART3_RX}
  PB12: {0: [SPI2_NSS, I2S2_WS], 1: EVENTOUT, 2: TIM1_BKIN, 3: TSC_G6_IO2, 4: USART3_CK,
         5: TIM15_BKIN}
  PB13: {0: [SPI2_SCK, I2S2_CK], 2: TIM1_CH1N, 3: TSC_G6_IO3, 4: USART3_CTS, 5: I2C2_SCL}
  PB14: {0: [SPI2_MISO, I2S2_MCK], 1: TIM15_CH1, 2: TIM1_CH2N, 3: TSC_G6_IO4, 4: USART3_RTS,
         5: I2C2_SDA}
  PB15: {0: [SPI2_MOSI, I2S2_SD], 1: TIM15_CH2, 2: TIM1_CH3N, 3: TIM15_CH1N}
  # Port C (AF0-AF1 only)
  PC0: {0: EVENTOUT}
  PC1: {0: EVENTOUT}
  PC2: {0: EVENTOUT, 1: [SPI2_MISO, I2S2_MCK]}
  PC3: {0: EVENTOUT, 1: [SPI2_MOSI, I2S2_SD]}
  PC4: {0: EVENTOUT, 1: USART3_TX}
  PC5: {0: TSC_G3_IO1, 1: USART3_RX}
  PC6: {0: TIM3_CH1}
  PC7: {0: TIM3_CH2}
  PC8: {0: TIM3_CH3}
  PC9: {0: TIM3_CH4}
  PC10: {0: USART4_TX, 1: USART3_TX}
  PC11: {0: USART4_RX, 1: USART3_RX}
  PC12: {0: USART4_CK, 1: USART3_CK}
  PC13: {}
  PC14: {}
  PC15: {}
  # Port D: only PD2 on LQFP64
  PD2: {0: TIM3_ETR, 1: USART3_RTS}
  # Port F: only PF0/PF1 on LQFP64
  PF0: {0: CRS_SYNC}
  PF1: {}
# Analog (additional) functions per pin: ADC inputs, DAC outputs, comparator inputs.
# Also the other "additional functions" of table 13 (RTC, wake-up, USB and oscillator pins),
# which are selected by their peripheral rather than by an AF number. Comparator inverting
# inputs are named by their COMPx_CSR INSEL code (4: PA4, 5: PA5, 6: PA0 for COMP1 / PA2 for COMP2).
analog:
  PA0: [ADC_IN0, COMP1_INM6, RTC_TAMP2, WKUP1]
  PA1: [ADC_IN1, COMP1_INP]
  PA2: [ADC_IN2, COMP2_INM6, WKUP4]
  PA3: [ADC_IN3, COMP2_INP]
  PA4: [ADC_IN4, COMP1_INM4, COMP2_INM4, DAC_OUT1]
  PA5: [ADC_IN5, COMP1_INM5, COMP2_INM5, DAC_OUT2]
  PA6: [ADC_IN6]
  PA7: [ADC_IN7]
  PA11: [USB_DM]
  PA12: [USB_DP]
  PB0: [ADC_IN8]
  PB1: [ADC_IN9]
  PB5: [WKUP6]
  PB15: [RTC_REFIN, WKUP7]
  PC0: [ADC_IN10]
  PC1: [ADC_IN11]
  PC2: [ADC_IN12]
  PC3: [ADC_IN13]
  PC4: [ADC_IN14]
  PC5: [ADC_IN15, WKUP5]
  # RTC_OUT: the alarm or calibration output (modm lists the two as out_alarm / out_calib).
  PC13: [RTC_TAMP1, RTC_TS, RTC_OUT, WKUP2]
  PC14: [OSC32_IN]
  PC15: [OSC32_OUT]
  PF0: [OSC_IN]
  PF1: [OSC_OUT]
# Pins with a fixed use after reset: SWD (PA13 SWDIO, PA14 SWCLK), the crystal (PF0 OSC_IN, PF1 OSC_OUT), BOOT0 is not a GPIO.
reserved: {PA13: SWDIO, PA14: SWCLK, PF0: OSC_IN, PF1: OSC_OUT}
