# A product matrix of two instances, one of which fails: the gyro stuck for 0.3 s is
# caught (failsafe within 120 ms), for 0.05 s it is not (no failsafe at all, the
# criterion's metric is missing). ctest harness.campaign_failed_instance_reproduces: the
# suite fails, writes stuck_matrix@0.yaml out, and that file alone fails the same way.
name: stuck_matrix
labels: [campaign]
rig: paper-450
duration_s: 3
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_stuck, target: gyro, start_s: 2.4, end_s: 2.7}
criteria:
  failsafe_latency_ms: {max: 120}
matrix:
  vary:
    faults[0].width_s: {values: [0.05, 0.3]}
