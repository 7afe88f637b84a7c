# SysTick (processor clock and HCLK/8), TIM2 and USART1 on every clock of the walk (HSI,
# HSI48, PLL from HSI/2 and from HSE, HPRE and PPRE, back to HSI), then a HAL-style tick
# across a clock switch. tests/clock_walk.py runs it and checks every interval against the
# virtual time of its USART1 bytes. Image: build/test-images/clock_walk.elf.
name: clock_walk
description: time is right after every clock change (issue 14)
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 5
criteria:
  console: {match: "clock_walk done", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
