# Link fault: for 1 s from 5 s the bench's transmitter runs 8 % slow, beyond what the USART's
# receiver tolerates (RM0091 27.5.4: 3.41 % at 16x oversampling with BRR[3:0] != 0). Bits are
# misread and stop bits sampled low: the USART sets FE (and NF) with RXNE, the firmware drops
# those bytes and counts them, no frame passes, and after link_timeout_s (0.5 s) it must hold
# the ESCs at the safe pulse; it takes control back with the first good frame. (`hil gate
# --coverage` shows Link_IRQHandler's line-error branch run by this case; a coverage criterion
# here would put coverage files in the bundle, and their counts vary from run to run.)
name: link_baud_error
labels: [fault]
rig: paper-450
duration_s: 8
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: link_baud_error, target: rx, start_s: 5.0, end_s: 6.0, value: -0.08}
criteria:
  failsafe_latency_ms: {min: 400, max: 620}   # not before the timeout, not much after
  recovery_ms: {max: 120}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
