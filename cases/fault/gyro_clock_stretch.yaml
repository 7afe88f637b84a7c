# Bus fault: from 7 s the gyro holds SCL low (clock stretching without end, a hung
# bus) until 7.5 s. Every sensor read then times out at the firmware's 2 ms in-period
# deadline: the ESCs must go to the safe pulse within one period, the I2C master be
# reset each period, and control resume once the bus is released.
name: gyro_clock_stretch
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: clock_stretch, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  deadline.missed_periods: {max: 0}   # the safe pulse is still written every period
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
