# Link fault: for 1 s from 5 s every byte the bench sends has one bit flipped. The CRC
# rejects every frame, so the link falls silent for the firmware: after link_timeout_s
# (0.5 s) it must hold the ESCs at the safe pulse, and take control back with the
# first good frame (the heartbeat comes every 0.1 s).
name: link_corrupt
labels: [fault]
rig: paper-450
duration_s: 8
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: link_corrupt, target: rx, start_s: 5.0, end_s: 6.0}
criteria:
  failsafe_latency_ms: {min: 400, max: 620}   # not before the timeout, not much after
  recovery_ms: {max: 120}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
