# The ADC (RM0091 13) as a HAL user drives it: calibration time, VDDA from VREFINT and the
# die temperature from the factory values in system memory, conversion times against TIM3,
# a circular DMA sequence, overrun, the analog watchdog, PCLK/4, and the board's analog inputs:
# a fixed 1.5 V and the flight battery's sag under the motors' current; TIM2-paced DMA of the DAC's pin. Image: build/test-images/adc.elf.
name: adc
description: ADC calibration, internal channels with factory calibration, timing, DMA, overrun, watchdog
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: boards/paper-rig-vbat.yaml
duration_s: 2
criteria:
  console: {match: "PASS adc_calibration\nPASS adc_ready\n[^\n]*\nPASS adc_vdda_from_vrefint\n[^\n]*\nPASS adc_temperature\n[^\n]*\n[^\n]*\nPASS adc_conversion_time\n[^\n]*\nPASS adc_dma_circular_sequence\nPASS adc_overrun\nPASS adc_analog_watchdog\n[^\n]*\nPASS adc_pclk4_conversion_time\n[^\n]*\n[^\n]*\nPASS adc_tim2_paced_dma_of_the_dac\n[^\n]*\nPASS adc_fixed_source\n[^\n]*\n[^\n]*\nPASS adc_battery_sags_with_motor_current\nDONE\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
