# Fig. 7 on the paper's linear model (7), model-in-the-loop: step 0 -> 1 rad with the CNF law (9)-(10), observer off,
# printed gains (kp 0.1, kdu 0.01, kdd 0.1, beta 35, gamma pi/4).
name: fig7_cnf_model7
description: CNF step response 0 -> 1 rad on the paper's model (7), printed gains, no observer
labels: [paper, model]
rig: paper-450
plant: linear            # the paper's rate model (7) instead of the Bullet rig
duration_s: 10
seed: 1
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
# What the printed setting must show on this rig: it reaches the target without
# overshoot (the CNF's nonlinear damping), settles, and the 5 ms deadline holds.
# Erratum E7: with gamma = pi/4 the damping switches in early, so the rise is slow
# (about 2 s, 10-90 %); the retuned gamma/beta of the tuning study is a separate case.
criteria:
  rise_time_s: {max: 3.0}
  overshoot_pct: {max: 5}
  settling_time_s: {max: 6.0}
  steady_state_error_rad: {max: 0.02}
  deadline.missed_periods: {max: 0}
  deadline.worst_latency_us: {max: 5000}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
  resets: {max: 0}
