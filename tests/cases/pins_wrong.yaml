# A pin criterion that cannot hold on tests/firmware/pins.c: LD3 toggles every 100 ms, not 50.
name: pins_wrong
link: false
mode: off
arm_at_s: null
board: stm32f072b-disco
duration_s: 0.5
criteria:
  pins:
    ld3_red: {toggle_interval_ms: {max: 50}}
