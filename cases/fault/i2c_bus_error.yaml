# Bus fault: 5 ms of glitches on the I2C lines from 7 s puts a START or STOP out of place
# (BERR) in the read of that period; the I2C error interrupt ends it, that period runs with
# the motors safe, and the next read succeeds.
name: i2c_bus_error
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_bus_error, target: accel_bus, start_s: 7.0, end_s: 7.005}
criteria:
  failsafe_latency_ms: {max: 7}   # the read in flight at 7 s, or the next one
  recovery_ms: {max: 12}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  events: {match: "i2c I2C[12] bus error \\(BERR\\)", from_s: 7.0, to_s: 7.005}
