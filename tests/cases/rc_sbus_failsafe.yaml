# The SBUS receiver loses its transmitter: fig7_cnf_rc_sbus's step to 1 rad from the receiver's
# channel 2, then from 6 s every frame carries SBUS's frame-lost and failsafe flags (the channel
# values still 1 rad). The flight firmware (firmware/src/rc_input.cpp) takes the stick's centre
# on failsafe, 0 rad, so the rig returns to level: 4 s later the step's error is nearly the whole
# step. A firmware that kept flying the last channel value would end at 1 rad and fail here.
name: rc_sbus_failsafe
description: SBUS failsafe from 6 s; the firmware's reference goes to the stick centre (0 rad)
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
  - {at_s: 0.005, rc: sbus, usart: usart2, frame_interval_ms: 7, failsafe_s: [6, 10],
     channels: {1: 1500, 2: {reference: {range_rad: [-1, 1]}}, 3: 1000, 4: 1500}}
criteria:
  rise_time_s: {max: 3.0}                  # the step came from the receiver
  steady_state_error_rad: {min: 0.9}       # and the failsafe took it back to 0 rad
  guest_errors: {max: 0}
  resets: {max: 0}
