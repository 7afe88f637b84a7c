# The loop of poll_idle_gpio on an unmodelled register (tests/firmware/poll_idle.c, POLLED=2:
# USB_ISTR.RESET; USB stays unmodelled): 2 s on SysTick, checked against TIM2. Every poll is
# the bench's gap (unmodelled_accesses), none the firmware's mistake, the block logged once.
# Image: build/test-images/poll_idle_usb.elf.
name: poll_idle_usb
description: 2 s polling USB_ISTR, an unmodelled register
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 2.2
criteria:
  console: {match: "tim2_us [0-9]+ seen 0\nPASS poll_idle_usb_2s", never: "FAIL"}
  unmodelled_accesses: {min: 1}
  guest_errors: {max: 0}
  events: {match: "unmodelled addr 0x40005C44 pc 0x080[0-9A-F]+: USB not modelled \\(read, size 4\\)"}
