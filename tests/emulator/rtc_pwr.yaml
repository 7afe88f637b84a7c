# PWR and the RTC (RM0091 5, 22) as a HAL user drives them, timed by TIM3 from HSI: DBP, the RTC
# on the LSI, init mode behind the WPR keys, one RTC second against TIM3, the leap day of 2024,
# alarm A on EXTI line 17 and NVIC line 2, the backup registers, VREFINTRDY and the PVD.
# Image: build/test-images/rtc_pwr.elf.
name: rtc_pwr
description: RTC calendar on the LSI, its second against TIM3, alarm A interrupt, backup registers, PWR
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 5
criteria:
  console: {match: "PASS rtc_clock_lsi\nPASS rtc_init_mode\nrtc_second_tim3_ticks [0-9]+\nPASS rtc_second_on_lsi\nrtc_alarm_tim3_ticks [0-9]+\nPASS rtc_alarm_a_irq\nPASS rtc_leap_day\nPASS rtc_alarm_cleared\nPASS rtc_backup_registers\nPASS pwr_vrefintrdy_pvd\nDONE\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
