# Bus fault: the L3GD20 drops off the bus (NACKs its address) for 0.5 s while the CNF
# loop holds 0.5 rad. The firmware must put every ESC at its safe pulse within a
# period or two, then take control back when the gyro answers again.
name: gyro_absent
labels: [fault]
rig: paper-450
duration_s: 12
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: device_absent, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}   # 5 ms period + up to one I2C transaction
  recovery_ms: {max: 12}
  deadline.unsampled_periods: {min: 99, max: 101}   # 0.5 s of periods without a gyro sample
  steady_state_error_rad: {max: 0.05}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  resets: {max: 0}
