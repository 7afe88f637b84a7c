# fig7_cnf_rc_sbus with SBUS channel 2 held at 1500 us (0 rad): the link still sends the step to
# 1 rad, but the RC board's firmware takes its reference from the receiver, so it never steps
# and rise_time_s fails (ctest rc.sbus_channel_held_never_steps expects exit 1).
name: rc_sbus_channel_held
description: the Fig. 7 step over the link, SBUS channel 2 held at 0 rad; must fail (the receiver's reference rules)
labels: [board, rc]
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
     channels: {1: 1500, 2: 1500, 3: 1000, 4: 1500}}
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
