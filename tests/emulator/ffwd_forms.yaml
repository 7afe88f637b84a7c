# Polling loops of many Thumb instruction forms, each waiting 200 SysTick ticks (1 kHz): the
# fast-forward must run them forward without changing a result or a tick.
# Image: build/test-images/ffwd_forms.elf (tests/firmware/ffwd_forms.c), passed with --image.
name: ffwd_forms
description: polling loops the fast-forward runs forward give the results and ticks of running them
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 1.5
criteria:
  console: {match: "PASS ffwd_forms", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
