# Pins as a logic analyser sees them (issue 17 items 3 and 6): an LED toggled by GPIO, PWM from
# TIM3 on another LED, TIM1's complementary pair with its dead time, and a debug pin raised for
# each 5 ms period, each judged by pin criteria from the pin log. Image: build/test-images/pins.elf.
name: pins
description: GPIO, PWM, complementary outputs with dead time and a debug pin, judged at the pins
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: stm32f072b-disco
duration_s: 1
trace_pins: [ld3_red, PA8]          # trace.csv columns pin_ld3_red, pin_PA8 (tests/check_trace_pins.py)
criteria:
  console: {match: "pins running", never: "FAIL"}
  pins:
    ld3_red:                                   # PC6, a GPIO output: 100 SysTick ticks of 1 ms
      toggle_interval_ms: {min: 99.99, max: 100.01}
      edges: {min: 9, max: 10}
      level_at: [{t_s: 0.05, is: 0}, {t_s: 0.15, is: 1}, {t_s: 0.25, is: 0}]
    ld4_blue:                                  # PC7, TIM3_CH2: 1 MHz / 1000, CCR2 250
      from_s: 0.1
      period_ms: {min: 0.99999, max: 1.00001}
      high_ms: {min: 0.24999, max: 0.25001}
      duty_pct: {min: 24.99, max: 25.01}
    PA8:                                       # TIM1_CH1: 400 ticks of 125 ns, high 200 - 8 (dead time)
      from_s: 0.1
      period_ms: {min: 0.0499999, max: 0.0500001}
      high_ms: {min: 0.023999, max: 0.024001}
    PA7:                                       # TIM1_CH1N: the complement, also 8 ticks late
      from_s: 0.1
      high_ms: {min: 0.023999, max: 0.024001}
    PB12:                                      # the debug pin: one pulse per 5 ms period
      from_s: 0.1
      period_ms: {min: 4.9999, max: 5.0001}
      high_ms: {max: 0.5}
  latency:
    power_on_to_first_period: {from: event:reset, to: PB12, latency_us: {min: 5000, max: 5020}}   # 5 SysTicks after boot
    dead_time_ch1_to_ch1n: {from: PA8, from_edge: falling, to: PA7, to_edge: rising, from_s: 0.1, to_s: 0.2, latency_us: {min: 0.999, max: 1.001}}
    dead_time_ch1n_to_ch1: {from: PA7, from_edge: falling, to: PA8, to_edge: rising, from_s: 0.1, to_s: 0.2, latency_us: {min: 0.999, max: 1.001}}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
