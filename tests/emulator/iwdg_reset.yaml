# The IWDG resets a firmware that stops refreshing it, once, and the reset flag says so.
name: iwdg_reset
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.2
criteria:
  resets: {min: 1, max: 1}
  console: {match: "starting watchdog[^$]*PASS iwdg_reset_flag_set_then_cleared", never: "FAIL"}
