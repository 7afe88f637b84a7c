# Disturbance observer (Fig. 2, controller.md E4): CNF holding 0.5 rad, then a
# constant 0.05 N m torque about the hinge from 6 s on; without the observer the torque step leaves a steady-state offset.
name: dob_torque_step_off
labels: [paper, observer]
rig: paper-450
duration_s: 12
mode: cnf
observer: false
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982, observer_hz: 20}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
disturbance:
  - {type: torque_step, at_s: 6.0, torque_N_m: 0.05}
criteria:
  steady_state_error_rad: {min: 0.1}    # without the observer the torque leaves an offset (about 0.18 rad)
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
