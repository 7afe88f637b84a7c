# Fig. 7/8 comparison: linear PD u = kp*e - kd*yd with kd 0.02, step 0 -> 1 rad.
name: fig7_pd_kd002
description: PD with kp 0.1 and kd 0.02 on the paper-450 rig
labels: [paper]
rig: paper-450
duration_s: 10
seed: 1
mode: pd
params: {kp: 0.1, kd: 0.02}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
# The paper's "undamped" PD: a fast rise paid for with a large overshoot.
  rise_time_s: {max: 0.5}
  overshoot_pct: {min: 25}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
