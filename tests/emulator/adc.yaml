# The ADC (RM0091 13) as a HAL user drives it: calibration time, VDDA from VREFINT and the
# die temperature from the factory values in system memory, conversion times against TIM3,
# a circular DMA sequence, overrun, the analog watchdog, PCLK/4. Image: build/test-images/adc.elf.
name: adc
description: ADC calibration, internal channels with factory calibration, timing, DMA, overrun, watchdog
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  console: {match: "PASS adc_calibration\nPASS adc_ready\n[^\n]*\nPASS adc_vdda_from_vrefint\n[^\n]*\nPASS adc_temperature\n[^\n]*\n[^\n]*\nPASS adc_conversion_time\n[^\n]*\nPASS adc_dma_circular_sequence\nPASS adc_overrun\nPASS adc_analog_watchdog\n[^\n]*\nPASS adc_pclk4_conversion_time\nDONE\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
