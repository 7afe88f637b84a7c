# ESC protocols decoded at the pins (board esc-frames): TIM3's DMA burst sends DShot frames
# on PA6 at a 3.375 us bit (8 MHz / 27, within 10 % of DShot300's 3.333 us), TIM2 a 187.5 us
# OneShot125 pulse on PA1. The decoder must take 1046 / telemetry 0 and 1, and 1048, and
# report the wrong CRC and the 15-bit frame as esc_frame_error events, two in all, without
# stopping the run; the rig's motors see the decoded throttle (the last frame, 1048: a servo
# pulse of 1000 + 1000 x 1000/1999 = 1500.25 us; OneShot125's half throttle: 1500 us).
# Image: build/test-images/esc_frames.elf, passed with --image.
name: esc_frames
description: DShot frames (good, bad CRC, 15 bits, telemetry bit) and a OneShot125 pulse decoded at the pins
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: boards/esc-frames.yaml
duration_s: 0.05
criteria:
  console: {match: "PASS esc_frames_sent", never: "FAIL"}
  esc.frame_errors: {min: 2, max: 2}
  esc.frames: {min: 3, max: 3}
  events: {match: "esc_command motor 2 oneshot125 pulse 187\\.500 us throttle 0\\.500\n(?:[^\n]*\n)*esc_frame motor 1 dshot300 throttle 1046 telemetry 0\n(?:[^\n]*\n)*esc_frame_error motor 1 dshot300: CRC 0x7, expected 0x6 \\(frame 0x82C7\\)\n(?:[^\n]*\n)*esc_frame motor 1 dshot300 throttle 1046 telemetry 1\n(?:[^\n]*\n)*esc_frame_error motor 1 dshot300: 15 bits before the gap, not 16\n(?:[^\n]*\n)*esc_frame motor 1 dshot300 throttle 1048 telemetry 0\n"}
  max_esc_us: {min: 1500.2, max: 1500.3}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
