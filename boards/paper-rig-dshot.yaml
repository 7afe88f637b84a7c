# The paper's rig with DShot300 ESCs: the same flight controller and pins as paper-rig, the
# ESCs reading DShot300 frames that TIM3 and its update DMA (a burst into CCR1..CCR4) drive.
name: paper-rig-dshot
description: paper-rig with DShot300 ESCs on TIM3 (timer + DMA); sensors on I2C1, link on USART1
mcu: stm32f072rb
crystal_hz: 8000000
esc_protocol: dshot300
escs:
  - {motor: 1, timer: tim3, channel: 1, pin: PA6}
  - {motor: 2, timer: tim3, channel: 2, pin: PA7}
  - {motor: 3, timer: tim3, channel: 3, pin: PB0}
  - {motor: 4, timer: tim3, channel: 4, pin: PB1}
buses:
  i2c1: {scl: PB6, sda: PB7}
sensors:
  gyro: {chip: l3gd20, bus: i2c1, address: 0x6B, drdy: PC1}   # SDO high
  accel: {chip: lsm303dlhc-accel, bus: i2c1, address: 0x19, int1: PC2}
  mag: {chip: lsm303dlhc-mag, bus: i2c1, address: 0x1E}
link: {usart: usart1, tx: PA9, rx: PA10, baud: 230400}
debug_pins: {swdio: PA13, swclk: PA14}
