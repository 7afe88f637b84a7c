# Sensor fault: from 2.3 s, in the middle of a 1 rad CNF step while the rig turns at about
# 2.5 rad/s, the gyro's scale goes to 4x (sensor_scale 3) for 0.3 s. The reading jumps
# beyond 95 % of the 500 dps full scale: the firmware must hold every ESC at the safe pulse
# within a period (a firmware without the trust limit flies on it, failsafe_latency_ms
# never reached), hold its estimate, and be driven again once the fault is gone. A scale
# error that keeps the reading inside the trust limit only changes the damping and
# cannot be seen by one gyro.
name: gyro_scale
labels: [fault]
rig: paper-450
duration_s: 8
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
faults:
  - {type: sensor_scale, target: gyro, start_s: 2.3, end_s: 2.6, value: 3}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.05}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
