# A pin criterion on a name the board does not give.
name: pin_unknown
board: stm32f072b-disco
duration_s: 0.5
criteria:
  pins:
    ld9_purple: {edges: {min: 1}}
