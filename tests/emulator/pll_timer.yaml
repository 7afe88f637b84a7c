# Switching SYSCLK from the 8 MHz HSI to the 48 MHz PLL makes TIM3 count six times
# faster, against USART1 bytes clocked from the HSI. Image: build/test-images/pll_timer.elf.
name: pll_timer
description: the PLL changes how fast the timers count
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  console: {match: "PASS pll_sysclk_switched\n[^$]*PASS timer_counts_8mhz_on_hsi\nPASS timer_counts_six_times_faster_on_the_pll", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
