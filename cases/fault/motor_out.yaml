# Actuator fault: motor 1's ESC sees no PWM signal for 0.3 s from 7 s (a broken signal
# wire). The firmware has no motor feedback (no RPM or current sensing), so its reaction
# is the loop's: it must keep driving (no failsafe: the other motors stay above the safe
# pulse) and bring the angle back to the reference after the rig has swung. A
# firmware that stopped controlling would leave the angle off (steady_state_error_rad);
# one that froze its command would not swing back either.
name: motor_out
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: motor_out, target: "1", start_s: 7.0, end_s: 7.3}
criteria:
  steady_state_error_rad: {max: 0.05}
  min_esc_us: {min: 1000}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
