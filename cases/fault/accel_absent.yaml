# Bus fault on the accelerometer: it NACKs its address for 0.5 s from 7 s. The period's
# accelerometer read fails, so the sample is not used (FaultI2C): the ESCs must go to
# the safe pulse within a period or two and be driven again once it answers. A firmware
# that went on with the gyro alone would never reach the safe pulse (failsafe_latency_ms
# unmeasured).
name: accel_absent
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: device_absent, target: accel, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.05}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
