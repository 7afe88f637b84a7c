# Sensor fault: for 0.3 s from 7 s the gyro reads 600 dps more than the truth on every
# axis (sensor_bias in a short window). Beyond 95 % of the 500 dps full scale the firmware
# must not trust it: the ESCs go to the safe pulse within a period and are driven again
# with the first plausible sample. The estimate must hold meanwhile: before it did,
# the filter integrated the 600 dps for 0.3 s (3 rad) and the angle was still 0.25 rad
# off at the end of the run; now steady_state_error_rad stays below 0.02. A bias that
# stays inside the trust limit cannot be told from a rate by one gyro: gyro_drift shows
# what it does.
name: gyro_bias_spike
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_bias, target: gyro, start_s: 7.0, end_s: 7.3, value: 600}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.02}   # 0.25 when the implausible rate was integrated
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
