# Fig. 4: the same open-loop doublet and constant torque as fig3, with the disturbance
# observer on (omega_Q 20 Hz, model (7)): it estimates the torque as an input
# disturbance and cancels it, so the rate follows the model's prediction for the
# doublet alone.
name: fig4_doublet_observer_on
labels: [paper, observer]
rig: paper-450
duration_s: 5
mode: identify
observer: true
params: {ident_amplitude: 0.01, ident_unit_s: 0.5, ident_sequence: 1, observer_hz: 20}
arm_at_s: 1.5
disturbance:
  - {type: torque_step, at_s: 1.5, torque_N_m: 0.002}
criteria:
  model_fit_pct: {min: 70}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
