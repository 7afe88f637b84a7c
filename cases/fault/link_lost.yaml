# Link fault: the bench's bytes stop reaching the firmware for 1 s (a cut cable).
# With link_timeout_s 0.5 the firmware must hold every ESC at the safe pulse about
# 0.5 s into the silence, and fly again once the heartbeat gets through.
name: link_lost
labels: [fault]
rig: paper-450
duration_s: 12
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982, link_timeout_s: 0.5}
arm_at_s: 1.5
link_heartbeat_s: 0.1
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: link_lost, target: rx, start_s: 7.0, end_s: 8.0}
criteria:
  failsafe_latency_ms: {min: 400, max: 620}   # timeout after the last heartbeat before the cut
  recovery_ms: {max: 120}                     # the first heartbeat after the cut
  steady_state_error_rad: {max: 0.05}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
