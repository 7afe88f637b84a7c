# The low-power modes (RM0091 5.3, tables 16-19) on a test image of ours (tests/firmware/lowpower.c):
# Stop from the 48 MHz PLL until the RTC's 100 ms wakeup timer (the RTC measures the time slept;
# SYSCLK is HSI after it; SysTick and TIM2 at 8 MHz against the LSI's next wakeup period; TIM2
# frozen in Stop), Standby left by a rising edge on WKUP1 (PA0, from the inputs) through a power
# reset that sets SBF and loses SRAM, and sleep-on-exit with the work in TIM3's interrupt.
# The events check the model's own account (the Stop's length, the wake-up, the Standby reset)
# beside the firmware's. Image: build/test-images/lowpower.elf.
name: lowpower
description: Stop until the RTC wakeup timer, HSI after it, Standby left by WKUP1, sleep-on-exit
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.8
inputs:
  - {at_s: 0.6, pin: PA0, level: high}
criteria:
  console: {match: "lowpower first boot\nPASS sysclk_pll_48mhz\nstop_slept_rtc_ms (9[0-9]|10[0-3])\nPASS stop_until_rtc_wakeup\nPASS stop_exit_on_hsi\nPASS wuf_after_rtc_wakeup\ntim2_ticks_across_stop [0-9]{1,3}\nPASS tim2_frozen_in_stop\nsystick_ms_per_rtc_period 100\ntim2_ticks_per_rtc_period 8[0-9]{5}\nPASS systick_on_hsi_after_stop\nPASS tim2_on_hsi_after_stop\nstandby_enter\nlowpower boot after standby\nPASS standby_sbf\nPASS standby_wuf_wkup1\nsram_marker_words_kept 0\nPASS standby_sram_lost\nPASS csbf_cwuf\nPASS rtc_ran_through_standby\nsleep_on_exit updates 10 main_loop_runs 0\nPASS sleep_on_exit\nDONE\n", never: "FAIL"}
  events: {match: "low_power Stop entered, regulator in run mode\n(.*\n)*low_power wake-up: EXTI interrupt\n(.*\n)*low_power Stop exit after 9[0-9]{7} ns asleep, SYSCLK on HSI\n(.*\n)*low_power Standby entered\n(.*\n)*low_power wake-up: WKUP1 rising edge\n(.*\n)*reset power reset: wake-up from Standby \\(out of Standby: SRAM lost, PWR_CSR.SBF set\\)"}
  resets: {min: 1, max: 1}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
