# Sensor fault: for 6 ms at 7 s the gyro reads 600 dps more than the truth (a spike, e.g.
# a shock). Beyond 95 % of the 500 dps full scale the firmware must not trust it: the
# ESCs go to the safe pulse for that period only and control resumes with the next
# sample.
name: gyro_spike
labels: [fault]
rig: paper-450
duration_s: 9
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_spike, target: gyro, start_s: 7.0, value: 600}
criteria:
  failsafe_latency_ms: {max: 8}
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.02}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
