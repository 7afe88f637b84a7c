# Mode MotorsOff, armed, with a reference step: the firmware runs its loop and its
# telemetry but must never drive the ESCs above the safe pulse.
name: motors_off
labels: [firmware]
rig: paper-450
duration_s: 4
mode: off
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
  max_esc_us: {max: 1000.5}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
