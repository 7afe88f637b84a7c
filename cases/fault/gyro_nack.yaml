# Bus fault: from 7 s the gyro acknowledges its address but not the sub-address byte
# (NACK on data), for 0.5 s. Every read fails: the ESCs go to the safe pulse within a
# period, and control resumes when the device answers again.
name: gyro_nack
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_data_nack, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}   # the next read after the fault starts, within two periods
  recovery_ms: {max: 12}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
