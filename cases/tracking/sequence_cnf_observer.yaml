# A sequence of references and disturbances in one case: CNF with the observer follows
# a ramp, a doublet and a slow sine sweep while a gust and a torque pulse act on the
# hinge. The tracking error stays bounded throughout.
name: sequence_cnf_observer
labels: [tracking, observer]
rig: paper-450
duration_s: 30
mode: cnf
observer: true
arm_at_s: 1.5
reference:
  - {type: ramp, at_s: 2.0, value_rad: 0.5, duration_s: 3.0}
  - {type: doublet, at_s: 8.0, amplitude_rad: 0.2, width_s: 2.0}
  - {type: sine_sweep, at_s: 14.0, amplitude_rad: 0.2, f0_hz: 0.05, f1_hz: 0.3, duration_s: 12.0}
disturbance:
  - {type: gust, at_s: 6.0, intensity_N_m: 0.01, bandwidth_hz: 2.0, duration_s: 6.0}
  - {type: torque_pulse, at_s: 27.0, torque_N_m: 0.05, width_s: 0.5}
criteria:
  max_tracking_error_rad: {max: 0.45}   # the doublet's reversal is itself a 0.4 rad jump
  tracking_iae_rad_s: {max: 3.0}      # CNF with the printed gains is slow (rise about 2 s): it lags
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
