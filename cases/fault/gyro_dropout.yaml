# Sensor fault: from 7 s the gyro converts no new samples (data-ready never set), for
# 0.5 s. The firmware reads its output registers anyway and gets the same value every
# period: after 20 identical periods it must call the gyro stuck and hold the ESCs at
# the safe pulse, and resume once samples flow again.
name: gyro_dropout
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_dropout, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 120}
  recovery_ms: {max: 12}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
