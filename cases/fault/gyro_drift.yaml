# Sensor fault: from 5 s the gyro's bias drifts at 2 dps per second (a warming sensor),
# reaching 10 dps (0.17 rad/s) by the end. The firmware estimates the bias once, at rest.
# Two errors follow, and the bench shows both: the complementary filter's estimate lags
# by about p T b / (1 - p) = 0.09 rad, and the CNF's damping term reads the bias as a
# rate, holding the angle off by about b (kdu + kdd) / kp = 0.19 rad. The loop stays
# stable and the error bounded; a bias this large needs in-flight bias estimation.
name: gyro_drift
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_drift, target: gyro, start_s: 5.0, value: 2.0}
criteria:
  steady_state_error_rad: {max: 0.25}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
