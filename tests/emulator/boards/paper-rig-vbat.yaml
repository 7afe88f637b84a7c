# The paper rig plus analog inputs for the ADC test image: the battery through a 1/11 divider on PA1, a fixed 1.5 V on PA4.
name: paper-rig-vbat
description: the paper rig with a battery sense divider (10k over 1k) on PA1 and a 1.5 V reference on PA4
mcu: stm32f072rb
crystal_hz: 8000000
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
analog:
  vbat_sense: {pin: PA1, battery_gain: 0.0909091}
  vref_1v5: {pin: PA4, volts: 1.5}
