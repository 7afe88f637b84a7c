# An absent I2C address sets NACKF, then the automatic STOP sets STOPF and frees the bus
# (RM0091 26.4.8). Image: build/test-images/i2c_nack.elf, passed with --image.
name: i2c_nack
description: an absent I2C address sets NACKF, then STOPF
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  console: {match: "PASS i2c_absent_address_sets_nackf\nPASS i2c_nackf_comes_before_stopf\n[^$]*PASS i2c_bus_free_after_stop\nPASS i2c_icr_clears_nackf_and_stopf\ndone", never: "FAIL"}
  events: {match: "i2c I2C1 addr 0x50 W NACK"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
