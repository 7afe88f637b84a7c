# hil tune's own test (tests/tune_case.cmake): a CNF step 0 -> 1 rad on the paper's model (7),
# short enough for a few evaluations, printed gains as the starting point.
name: tune_step
description: CNF step 0 -> 1 rad on model (7), printed gains, 10 s
labels: [harness]
rig: paper-450
plant: linear
duration_s: 10
seed: 1
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
  deadline.missed_periods: {max: 0}
