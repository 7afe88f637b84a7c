# A HAL-style polling image (tests/firmware/hal_poll.c): 48 MHz PLL clock, SysTick tick,
# I2C1 memory reads polled with tick timeouts. It must run unmodified: identity checked,
# 200 gyro + accelerometer reads without a failure, and no access to anything unmodelled.
# Image: build/test-images/hal_poll.elf, passed with --image. Also the speed benchmark's
# polling-heavy image.
name: hal_poll
description: HAL-style polling I2C reads every 5 ms, the core never sleeping
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 2.0
criteria:
  console: {match: "PASS hal_poll_200_reads", never: "FAIL", from_s: 0.9, to_s: 1.6}   # 200 periods of 5 ms after start-up
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
