# ESC arming sequence: Arm at 0.5 s comes before the ESCs have seen the safe pulse for
# esc_arming_s (1 s) and before the gyro bias is known. The firmware must refuse it, so
# the motors are never driven although a reference follows.
name: arm_before_escs_ready
labels: [firmware]
rig: paper-450
duration_s: 4
mode: pd
arm_at_s: 0.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
  max_esc_us: {max: 1000.5}
  firmware.boots: {min: 1, max: 1}      # the firmware runs (not a silent image) ...
  deadline.missed_periods: {max: 0}     # ... and writes the safe pulse every period
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
