# The esc_frames test image's board: motor 1's ESC reads DShot300 on TIM3 CH1 (PA6), motor 2's
# OneShot125 on TIM2 CH2 (PA1); the console on USART1.
name: esc-frames
description: one DShot300 and one OneShot125 ESC input, for the esc_frames test image
mcu: stm32f072rb
escs:
  - {motor: 1, timer: tim3, channel: 1, pin: PA6, protocol: dshot300}
  - {motor: 2, timer: tim2, channel: 2, pin: PA1, protocol: oneshot125}
link: {usart: usart1, tx: PA9, rx: PA10, baud: 115200}
debug_pins: {swdio: PA13, swclk: PA14}
