# The bench's inputs on a test image of ours (tests/firmware/gpio_inputs.c): a PWM signal and a
# pulse train on PA1, the board's user button, bytes into USART2 and an expect/send step,
# each checked by the firmware against numbers it knows on its own (EXTI edge counts, TIM2
# microseconds, the bytes). Image: build/test-images/gpio_inputs.elf.
name: gpio_inputs
description: pin signals, a button press and USART2 bytes from the case, as EXTI, TIM2 and USART2 see them
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: stm32f072b-disco
duration_s: 0.2
serial_ports:
  usart2: {rx: PA3, tx: PA2, baud: 115200}
inputs:
  - {at_s: 0.005, usart: usart2, text: "hello\n"}
  - {at_s: 0.02, pin: PA1, signal: pwm, freq_hz: 1000, duty: 0.25, until_s: 0.07}
  - {at_s: 0.09, pin: PA1, signal: pulses, count: 7, width_s: 20e-6, period_s: 100e-6}
  - {at_s: 0.11, pin: USER, press_s: 0.005}
  - {usart: usart2, expect: "READY\n", send: "go\n", delay_s: 0.001}
  - {at_s: 0.15, pin: PA1, signal: sweep, from_hz: 1000, to_hz: 3000, until_s: 0.16}
  - {at_s: 0.17, pin: PB4, level: low}
  - {at_s: 0.175, pin: PB4, level: released}
  - {at_s: 0.18, usart: usart2, text: "lost"}
criteria:
  console: {match: "echo: hello\nPASS usart2_rx_echoed\n(.*\n){3}PASS pwm_edges_counted\nPASS pwm_period\nPASS pwm_high_time\npulses 7\nPASS pulse_train_counted\nPASS pulse_train_timing\n(.*\n){2}PASS button_press\n.*\nPASS usart2_expect_reply\nPASS usart2_reply_delay\nsweep rises 20\nPASS sweep_edges_counted\nPASS level_low_then_released\n", never: "FAIL"}
  events: {match: "input PA1 pwm 1000 Hz duty 0.25 until 0.07 s\n(.*\n)*input PB4 level released\n(.*\n)*uart_rx_lost PA3 not routed to USART2_RX"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
