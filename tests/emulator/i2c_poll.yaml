# HAL-style flag polling on I2C1 (tests/firmware/i2c_poll.c): the L3GD20's WHO_AM_I and OUT
# registers read back to back for 2 s, every ISR flag waited for with a SysTick timeout; each
# pair's time on TIM2 must be the bus's. Image: build/test-images/i2c_poll.elf, passed with
# --image. Also the speed benchmark's flag-polling row.
name: i2c_poll
description: WHO_AM_I and OUT reads polled back to back for 2 s at 400 kHz
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 2.2
criteria:
  console: {match: "pairs [0-9]+ failures 0 ns_per_pair [0-9]+\nPASS i2c_poll_2s", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
