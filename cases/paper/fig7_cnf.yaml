# Fig. 7 of the paper: step 0 -> 1 rad with the CNF law (9)-(10), observer off,
# printed gains (kp 0.1, kdu 0.01, kdd 0.1, beta 35, gamma pi/4).
name: fig7_cnf
description: CNF step response 0 -> 1 rad on the paper-450 rig, printed gains, no observer
labels: [paper, walking-skeleton]
rig: paper-450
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
  # The firmware's own margins (telemetry): its period's work (sample, law, command,
  # telemetry queued) well inside the 2.5 ms before the PWM update that loads the
  # command, and at least 2 KiB of stack never touched.
  min_esc_us: {min: 999.5}           # every pulse inside the ESC range (1000..2000 us)
  max_esc_us: {max: 2000.5}
  firmware.max_work_us: {max: 2000}
  firmware.min_stack_free_bytes: {min: 2048}
