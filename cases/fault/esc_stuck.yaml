# Actuator fault: motor 1's ESC holds a 1000 us pulse (no thrust) whatever the firmware
# sends, for 0.3 s from 7 s. As for motor_out, the firmware cannot see it; its reaction
# is the loop's: motor 3 must take the differential command (esc3 well above hover
# during the fault) and the angle come back to the reference afterwards.
name: esc_stuck
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: esc_stuck, target: "1", start_s: 7.0, end_s: 7.3, value: 1000}
criteria:
  steady_state_error_rad: {max: 0.05}
  max_esc_us: {min: 1700}    # the loop pushes motor 3 hard to stop the swing
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
