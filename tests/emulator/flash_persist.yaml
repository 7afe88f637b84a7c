# A flash page programmed by the image survives a software reset (SYSRESETREQ), and the
# second boot sees SFTRSTF. Image: build/test-images/flash_persist.elf.
name: flash_persist
description: a page written to flash is still there after a software reset
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.2
criteria:
  resets: {min: 1, max: 1}
  console: {match: "PASS flash_half_words_programmed\nresetting\n[^$]*PASS flash_page_survives_software_reset", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
