# Fig. 7/8 comparison: linear PD u = kp*e - kd*yd with kd 0.033, step 0 -> 1 rad.
name: fig7_pd_kd0033
description: PD with kp 0.1 and kd 0.033 on the paper-450 rig
labels: [paper]
rig: paper-450
duration_s: 10
seed: 1
mode: pd
params: {kp: 0.1, kd: 0.033}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
# The text's "equal overshoot" PD (E8: the caption says 0.03): underdamped here;
# the equal-overshoot gain is found by search in the tuning study (issue 6).
  overshoot_pct: {min: 10}
  settling_time_s: {max: 8.0}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
