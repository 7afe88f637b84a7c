# The bench's gap and the firmware's mistake, apart: a read of CRS (not modelled) is one
# unmodelled access, a write to TIM3 with its clock off (RM0091 6.4.7) one guest error;
# each is logged with its address and the guest PC, and counted, while the image runs on.
name: unmodelled_access
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.2
criteria:
  unmodelled_accesses: {min: 1, max: 1}
  guest_errors: {min: 1, max: 1}
  events: {match: "unmodelled addr 0x40006C00 pc 0x080[0-9A-F]+: CRS not modelled \\(read, size 4\\)"}
  console: {match: "PASS still_running_after_unmodelled_accesses"}
