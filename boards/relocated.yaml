# A board that moves everything the paper rig fixes: the ESCs on the advanced timer TIM1,
# the sensors on I2C2, the link on USART2. It checks that nothing in the bench or the
# firmware assumes the paper rig's wiring.
name: relocated
description: ESCs on TIM1 CH1-4 (PA8-PA11), sensors on I2C2 (PB10/PB11), link on USART2 (PA2/PA3); 8 MHz crystal
mcu: stm32f072rb
crystal_hz: 8000000
escs:
  - {motor: 1, timer: tim1, channel: 1, pin: PA8}
  - {motor: 2, timer: tim1, channel: 2, pin: PA9}
  - {motor: 3, timer: tim1, channel: 3, pin: PA10}
  - {motor: 4, timer: tim1, channel: 4, pin: PA11}
buses:
  i2c2: {scl: PB10, sda: PB11}
sensors:
  gyro: {chip: l3gd20, bus: i2c2, address: 0x6B, drdy: PC4}
  accel: {chip: lsm303dlhc-accel, bus: i2c2, address: 0x19, int1: PC5}
  mag: {chip: lsm303dlhc-mag, bus: i2c2, address: 0x1E}
link: {usart: usart2, tx: PA2, rx: PA3, baud: 230400}
debug_pins: {swdio: PA13, swclk: PA14}
