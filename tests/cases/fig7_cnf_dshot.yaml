# Fig. 7 of the paper (cases/paper/fig7_cnf.yaml) with the ESCs on DShot300: board
# paper-rig-dshot, the flight firmware built for it (build/firmware-paper-rig-dshot/flight.elf,
# passed with --image) sends each period's command as DShot frames from TIM3's update DMA
# burst, at the TIM7 period-clock update after the control law writes it, as the PWM build's
# CCRs take effect at the next update. Same law, gains, rig and seed as fig7_cnf; its criteria,
# and its response within 2 % of fig7_cnf's as measured on the PWM build (rise 2.053 s,
# settling 3.999 s, IAE 0.8977 rad s, peak command 0.2172, no overshoot; the steady-state
# error, 0.001 rad, within 2 % of the step), and no frame the ESCs reject.
name: fig7_cnf_dshot
description: CNF step response 0 -> 1 rad, printed gains, no observer, ESCs on DShot300 (timer + DMA)
labels: [paper, board, esc]
rig: paper-450
board: paper-rig-dshot
duration_s: 10
seed: 1
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 1.0}
criteria:
  rise_time_s: {min: 2.012, max: 2.094}         # Fig. 7: max 3.0
  overshoot_pct: {max: 5}
  settling_time_s: {min: 3.919, max: 4.079}     # Fig. 7: max 6.0
  steady_state_error_rad: {max: 0.02}
  iae_rad_s: {min: 0.8797, max: 0.9156}
  peak_command: {min: 0.2128, max: 0.2215}
  deadline.missed_periods: {max: 0}
  deadline.worst_latency_us: {max: 5000}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
  resets: {max: 0}
  min_esc_us: {min: 999.5}
  max_esc_us: {max: 2000.5}
  firmware.max_work_us: {max: 2000}
  firmware.min_stack_free_bytes: {min: 2048}
  esc.frame_errors: {max: 0}
  esc.frames: {min: 7000}   # 4 ESCs x 200 frames a second from arming on, and the disarmed ones before
