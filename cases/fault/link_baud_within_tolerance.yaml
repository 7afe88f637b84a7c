# Link check: from 2 s to the end the bench's transmitter runs 3 % slow, inside what the
# USART's receiver tolerates (RM0091 27.5.4: 3.41 % at 16x oversampling with BRR[3:0] != 0).
# Every byte must arrive as sent: the step is flown as usual and the firmware's last
# telemetry shows no fault at all (FaultLinkRx would say a byte was dropped).
name: link_baud_within_tolerance
labels: [fault]
rig: paper-450
duration_s: 6
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: link_baud_error, target: rx, start_s: 2.0, value: -0.03}
criteria:
  steady_state_error_rad: {max: 0.02}
  firmware.last_faults: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
