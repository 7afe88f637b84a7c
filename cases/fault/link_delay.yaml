# Link fault: for 1 s from 5 s every byte the bench sends arrives 0.8 s late (a buffering
# radio). The firmware hears nothing from 5.0 to 5.8 s, longer than link_timeout_s
# (0.5 s): it must hold the ESCs at the safe pulse about 0.5 s after the last frame and
# fly again once frames arrive. A firmware without the link timeout would never reach
# the safe pulse (failsafe_latency_ms unmeasured); one that reacted to lateness rather
# than silence would trip earlier than 400 ms.
name: link_delay
labels: [fault]
rig: paper-450
duration_s: 8
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: link_delay, target: rx, start_s: 5.0, end_s: 6.0, value: 0.8}
criteria:
  failsafe_latency_ms: {min: 400, max: 620}
  recovery_ms: {max: 12}       # the delayed frames arrive from 5.8 s, before the window ends
  steady_state_error_rad: {max: 0.05}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
