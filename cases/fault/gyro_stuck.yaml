# Sensor fault: the gyro's output freezes at 7 s (the chip still answers on the bus).
# The firmware must notice the frozen value (100 ms of identical samples), hold every
# ESC at the safe pulse, and take control back once the readings move again.
name: gyro_stuck
labels: [fault]
rig: paper-450
duration_s: 12
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_stuck, target: gyro, start_s: 7.0, end_s: 8.0}
criteria:
  failsafe_latency_ms: {max: 120}   # 20 periods of 5 ms, plus one period
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.05}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
