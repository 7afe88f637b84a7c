# Actuator fault: from 6 s motor 1 gives 80 % of its commanded thrust. The disturbance
# observer (on top of CNF) sees the loss as an input disturbance and must cancel it:
# the angle comes back to the reference.
name: weak_motor_observer
labels: [fault, observer]
rig: paper-450
duration_s: 12
mode: cnf
observer: true
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: weak_motor, target: "1", start_s: 6.0, value: 0.8}
criteria:
  steady_state_error_rad: {max: 0.02}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
