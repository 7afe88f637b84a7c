# Unmodelled blocks and clock-gated peripherals are loud: every access is a
# guest error with address and PC, counted in the bundle.
name: unmodelled_access
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.2
criteria:
  guest_errors: {min: 2, max: 2}
  console: {match: "PASS still_running_after_unmodelled_accesses"}
