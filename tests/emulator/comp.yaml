# The comparators (RM0091 15) on a test image of ours (tests/firmware/comp.c): COMP1 with SW1
# (the DAC's PA4 on its PA1 input) against 1/2 VREFINT with high hysteresis; the image ramps the
# DAC and prints where COMP1OUT rises and falls, against VREFINT_CAL and DS9826's 31 mV; EXTI
# line 21; the ultra-low-power delay on TIM2's IC4. Image: build/test-images/comp.elf.
name: comp
description: COMP1 thresholds with hysteresis against the DAC, EXTI line 21, the propagation delay on TIM2 IC4
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  console: {match: "PASS comp_low_below_threshold\nCOMP1 OUT rises at DAC 764, expected 764\nPASS comp_rises_at_half_vrefint\nPASS comp_exti21_rising_edge\nCOMP1 OUT falls at DAC 724, expected 724\nPASS comp_falls_below_the_hysteresis\nPASS comp_exti21_ignores_the_fall\ntD ultra-low power 1[678] ticks of 125 ns\nPASS comp_ulp_delay_on_tim2_ic4\nDONE\n", never: "FAIL"}
  events: {match: "comp COMP1 OUT 1 on PA11\n"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
