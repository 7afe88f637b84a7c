# A criterion no rig can meet: the case must fail (exit 1) and name the criterion,
# the measured value and the limit.
name: impossible_rise
labels: [harness]
duration_s: 4
mode: cnf
arm_at_s: 1.2
reference:
  - {type: step, at_s: 1.5, value_rad: 1.0}
criteria:
  rise_time_s: {max: 0.01}
