# Harness contract: an events criterion fails the case when a line it forbids is in the
# event log. The i2c_nack image addresses an absent device, so "NACK" appears.
name: events_never_hit
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  events: {never: "i2c I2C1 addr 0x50 W NACK"}
