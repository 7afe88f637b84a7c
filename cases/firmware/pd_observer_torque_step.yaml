# The observer on top of PD (kd 0.09, the damped PD of Fig. 7): a constant 0.05 N m
# torque from 6 s must be rejected as with CNF (controller.md E4: observer with any mode).
name: pd_observer_torque_step
labels: [firmware, observer]
rig: paper-450
duration_s: 12
mode: pd
observer: true
params: {kp: 0.1, kd: 0.09, observer_hz: 20}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
disturbance:
  - {type: torque_step, at_s: 6.0, torque_N_m: 0.05}
criteria:
  steady_state_error_rad: {max: 0.02}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
