# Sensor fault: for 0.5 s from 7 s white noise of 400 dps rms is added to the gyro's
# input (a failing sensor, vibration). About a quarter of the samples land beyond 95 %
# of the 500 dps full scale: the firmware must hold the ESCs at the safe pulse at the
# first of them (within a few periods) and drive them again right after the window.
# Without the trust limit failsafe_latency_ms is never reached. Samples inside the limit
# still steer the loop: one gyro cannot tell noise from motion.
name: gyro_noise
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_noise, target: gyro, start_s: 7.0, end_s: 7.5, value: 400}
criteria:
  failsafe_latency_ms: {max: 25}
  recovery_ms: {max: 12}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
