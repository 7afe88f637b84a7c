# A loop polling a modelled register that never changes (tests/firmware/poll_idle.c, POLLED=1:
# GPIOC_IDR bit 13, pulled down, unconnected on paper-rig) for 2 s on SysTick, checked
# against TIM2. Image: build/test-images/poll_idle_gpio.elf. The speed benchmark compares
# it with poll_idle_usb (the same loop on an unmodelled register).
name: poll_idle_gpio
description: 2 s polling GPIOC_IDR, which never changes
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 2.2
criteria:
  console: {match: "tim2_us [0-9]+ seen 0\nPASS poll_idle_gpio_2s", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
