# Fig. 7 of the paper (cases/paper/fig7_cnf.yaml) flown from an RC receiver: board
# paper-rig-rc-sbus, the flight firmware built for it (build/firmware-paper-rig-rc-sbus/flight.elf,
# passed with --image) takes its reference from SBUS channel 2 on USART2 (100000 baud, 8E2,
# inverted), -1 rad at 1000 us, 1 rad at 2000 us; the link's SetReference only keeps the link
# alive. The bench is the receiver: a frame every 7 ms from 0.005 s, so one starts at the
# step (0.005 + 285 x 0.007 = 2.000 s) and carries 1 rad (2000 us, value 1792: exact); its
# last byte is in at 2.003 s (25 bytes x 120 us), 2.6 ms after the link's SetReference would
# be, the step's wait for the next 5 ms period included. Same law, gains, rig and seed as
# fig7_cnf; its criteria, and ctest rc.fig7_sbus_within_2pct checks rise, overshoot,
# settling, IAE and peak command against fig7_cnf's own run within 2 %.
name: fig7_cnf_rc_sbus
description: CNF step response 0 -> 1 rad, printed gains, no observer, reference from an SBUS receiver
labels: [paper, board, rc]
rig: paper-450
board: paper-rig-rc-sbus
duration_s: 10
seed: 1
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
inputs:
  - {at_s: 0.005, rc: sbus, usart: usart2, frame_interval_ms: 7,
     channels: {1: 1500, 2: {reference: {range_rad: [-1, 1]}}, 3: 1000, 4: 1500}}
criteria:
  rise_time_s: {max: 3.0}
  overshoot_pct: {max: 5}
  settling_time_s: {max: 6.0}
  steady_state_error_rad: {max: 0.02}
  deadline.missed_periods: {max: 0}
  deadline.worst_latency_us: {max: 5000}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
  resets: {max: 0}
  min_esc_us: {min: 999.5}
  max_esc_us: {max: 2000.5}
  firmware.max_work_us: {max: 2000}
  firmware.min_stack_free_bytes: {min: 2048}
  events: {never: "uart_rx_lost"}
