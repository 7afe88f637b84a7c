# Timer inputs on the chip (RM0091 18.3.19, 18.4.3, 19.4.11, 18.3.6): TIM3's update events clock
# TIM2 through ITR2, checked against TIM15's own microseconds; TIM14's TI1 on HSE/32 measures the
# board's crystal against the 8 MHz HSI; unread captures overcapture; TIM1 in PWM input mode measures
# the signal this case drives into PA8. Image: build/test-images/tim_capture.elf.
name: tim_capture
description: TRGO to ITR chaining, TIM14 capturing HSE/32, overcapture, PWM input
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.1
inputs:
  - {at_s: 0, pin: PA8, signal: pwm, freq_hz: 2500, duty: 0.3}
criteria:
  console: {match: "PASS tim2_counts_tim3_updates\nPASS hse_ready\n[^\n]*\nPASS tim14_ccr1_read_clears_cc1if\nPASS tim14_measures_hse_div32\nPASS tim14_overcapture_sets_cc1of\n[^\n]*\n[^\n]*\nPASS pwm_input_period\nPASS pwm_input_high_time\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
