# Timer inputs on the chip (RM0091 18.3.19, 18.4.3, 19.4.11, 18.3.6): TIM3's update events clock
# TIM2 through ITR2, checked against TIM15's own microseconds; TIM14's TI1 on HSE/32 measures the
# board's crystal against the 8 MHz HSI; unread captures overcapture. Image: build/test-images/tim_capture.elf.
name: tim_capture
description: TRGO to ITR chaining, TIM14 capturing HSE/32, overcapture
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.1
criteria:
  console: {match: "PASS tim2_counts_tim3_updates\nPASS hse_ready\n[^\n]*\nPASS tim14_ccr1_read_clears_cc1if\nPASS tim14_measures_hse_div32\nPASS tim14_overcapture_sets_cc1of\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
