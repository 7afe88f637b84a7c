# The paper's rig flown from an RC receiver: the same flight controller and pins as paper-rig,
# and an SBUS receiver on USART2's RX (PA3). The firmware takes its attitude reference from
# channel 2 (pitch), 1000 us = -1 rad, 1500 us = 0, 2000 us = 1 rad; the link on USART1 still
# sets mode, parameters and arming, and its SetReference only keeps the link alive.
name: paper-rig-rc-sbus
description: paper-rig with an SBUS receiver on USART2 RX (PA3) giving the reference on channel 2; link on USART1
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
rc_input: {protocol: sbus, usart: usart2, rx: PA3, reference_channel: 2, range_rad: [-1, 1]}
debug_pins: {swdio: PA13, swclk: PA14}
