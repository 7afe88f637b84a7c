# ST HAL's HAL_Delay on a 1 kHz SysTick (tests/firmware/hal_delay.c): 2 s of virtual time
# spinning on uwTick, then 2000 ticks checked against TIM2's microseconds. Image:
# build/test-images/hal_delay.elf, passed with --image. Also the speed benchmark's SysTick
# polling row.
name: hal_delay
description: HAL_Delay loops on SysTick for 2 s, checked against TIM2
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 2.2
criteria:
  console: {match: "ticks 2000 tim2_us [0-9]+\nPASS hal_delay_2s", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
