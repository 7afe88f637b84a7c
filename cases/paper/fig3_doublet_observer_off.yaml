# Fig. 3: open-loop doublet on u (mode identify) under a constant disturbance torque,
# observer off. The torque adds to the excitation, so the measured rate departs from
# what the rate model predicts for the doublet alone: a poor fit (compare fig4).
name: fig3_doublet_observer_off
labels: [paper, observer]
rig: paper-450
duration_s: 5
mode: identify
params: {ident_amplitude: 0.01, ident_unit_s: 0.5, ident_sequence: 1}
arm_at_s: 1.5
disturbance:
  - {type: torque_step, at_s: 1.5, torque_N_m: 0.002}
criteria:
  model_fit_pct: {max: 50}     # the disturbance dominates the prediction error
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
