# TIM3 CH1 PWM on PA6: 250 us of a 1000 us period at the pin (CCR/(ARR+1)); a CCR1
# written mid-period with preload takes effect at the next update event, not before.
# Image: build/test-images/pwm_ccr.elf, passed with --image.
name: pwm_ccr
description: PWM pulse width CCR/(ARR+1) at the pin; a new CCR at the next update
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.1
criteria:
  console: {match: "PASS pwm_ccr1_written_mid_period", never: "FAIL"}
  # the wave at the pin, then the CCR1 write, no change until the update loads it
  # ((?:[^p\n]|p[^w\n]|...)[^\n]*\n: a line that is not a pwm_wave event; RE2 has no lookahead)
  events: {match: "pwm_wave ch1 high 250\\.000 us period 1000\\.000 us\n(?:[^\n]*\n)*ccr_write TIM3 CCR1\n(?:(?:[^p\n]|p[^w\n]|pw[^m\n]|pwm[^_\n]|pwm_[^w\n])[^\n]*\n)*pwm_load TIM3 update loaded CCR\n(?:(?:[^p\n]|p[^w\n]|pw[^m\n]|pwm[^_\n]|pwm_[^w\n])[^\n]*\n)*pwm_wave ch1 high 600\\.000 us period 1000\\.000 us\n"}
  max_esc_us: {min: 599.5, max: 600.5}   # ESC1 is wired to PA6: the rig sees the pin
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
