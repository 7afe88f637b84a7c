# The clock security system's NMI is re-entered while CSSF stays set and stops once CSSC
# clears it (RM0091 6.2.7); QEMU patch 0007 makes a held NMI line re-pend on return.
# Image: build/test-images/css_nmi.elf, passed with --image.
name: css_nmi
description: the CSS NMI repeats until the handler clears CSSF
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.2
faults:
  - {type: crystal_failure, target: hse, start_s: 0.02, end_s: 0.2}
criteria:
  console: {match: "PASS hse_ready_then_csson\nNMI entries: 4\nPASS css_nmi_repeats_until_cssc\nPASS cssf_cleared_by_cssc\nPASS css_switched_hse_off", never: "FAIL"}
  events: {match: "clock clock security system: HSE failed"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
