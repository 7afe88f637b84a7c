# DMA to USART1, I2C1, USART2, WWDG and IWDG on every clock of the walk of clock_walk.yaml
# (one IWDG reset per clock first, then the walk). tests/clock_walk2.py runs it and checks
# every interval against the virtual time of the bundle (uart1_tx.tsv, events.tsv).
# Image: build/test-images/clock_walk2.elf.
name: clock_walk2
description: I2C, USART2, WWDG, IWDG and DMA pacing after every clock change (issue 14)
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 3
criteria:
  console: {match: "clock_walk2 done", never: "FAIL"}
  guest_errors: {max: 0}
  watchdog_resets: {min: 9, max: 9}
