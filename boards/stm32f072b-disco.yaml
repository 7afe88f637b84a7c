# ST's STM32F072B-DISCO (UM1690) as a flight controller: its own L3GD20 on SPI2 (UM1690 6.10,
# ST's BSP stm32f072b_discovery.h: SCK PB13, MISO PB14, MOSI PB15, CS PC0, INT1 PC1, INT2 PC2),
# its four LEDs and user button; an LSM303DLHC breakout on I2C1 (PB8/PB9) and the ESCs on TIM2
# at pins the board leaves free (the linear touch sensor takes PA2-PA7, PB0, PB1; USB PA11/PA12).
name: stm32f072b-disco
description: STM32F072B-DISCO; L3GD20 on SPI2, LSM303DLHC breakout on I2C1, ESCs on TIM2, link on USART1; no crystal
mcu: stm32f072rb
crystal_hz: 0   # X2 is not fitted (UM1690 6.6.1): HSI, or HSI48
escs:
  - {motor: 1, timer: tim2, channel: 1, pin: PA15}
  - {motor: 2, timer: tim2, channel: 2, pin: PB3}
  - {motor: 3, timer: tim2, channel: 3, pin: PB10}
  - {motor: 4, timer: tim2, channel: 4, pin: PB11}
buses:
  spi2: {sck: PB13, miso: PB14, mosi: PB15}
  i2c1: {scl: PB8, sda: PB9}
sensors:
  gyro: {chip: l3gd20, bus: spi2, cs: PC0, int1: PC1, drdy: PC2}
  accel: {chip: lsm303dlhc-accel, bus: i2c1, address: 0x19, int1: PC4}
  mag: {chip: lsm303dlhc-mag, bus: i2c1, address: 0x1E}
link: {usart: usart1, tx: PA9, rx: PA10, baud: 230400}
leds: {ld3_red: PC6, ld4_blue: PC7, ld5_orange: PC8, ld6_green: PC9}
buttons: {user: {pin: PA0, active: high}}
debug_pins: {swdio: PA13, swclk: PA14}
