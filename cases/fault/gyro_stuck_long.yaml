# Sensor fault, widened: the gyro's output freezes for 2 s from 2.2 s, in the middle of the
# step while the rig is moving. The firmware must call it stuck after 100 ms, hold every
# ESC at the safe pulse and its estimate, and drive them again with the first moving
# sample (the issue reported a 503 ms recovery from a 1 s stuck gyro; on this firmware
# every window tried, 1 or 2 s, before, during or after the step, recovers in 3-4 ms).
name: gyro_stuck_long
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_stuck, target: gyro, start_s: 2.2, end_s: 4.2}
criteria:
  failsafe_latency_ms: {max: 120}   # 20 periods of 5 ms, plus one period
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.05}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
