# Sensor fault: the gyro's X input goes beyond its full scale at 7 s (the output pins at
# 32767). The firmware must not trust a reading beyond 95 % of full scale: every ESC at
# the safe pulse within a period, control back once the reading is plausible again.
name: gyro_saturated
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_saturated, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}   # the first sample after the fault, plus one period
  recovery_ms: {max: 12}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  resets: {max: 0}
