# SysTick at 1 kHz with the core in WFI between interrupts: 1000 per virtual second.
# Image: build/test-images/systick_wfi.elf (tests/firmware/systick_wfi.c), passed with --image.
name: systick_wfi
description: QEMU's SysTick keeps its rate while the core sleeps (overlay fix of the 7.2 icount trap)
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 1.5
criteria:
  console: {match: "PASS systick_1khz_with_wfi", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
