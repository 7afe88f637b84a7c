# MCU fault: the PLL does not lock at power-up (PLLRDY never set, RM0091 6.2.3). The firmware
# must give up within its bounded wait, stay on HSI (8 MHz, the link's BRR set for it), say so
# in Boot (FaultClock, bit 5 = 32) and never drive the motors: the ESCs see no pulse at all,
# Arm at 1.5 s changes nothing, and no telemetry follows.
name: pll_no_lock
labels: [fault, firmware]
rig: paper-450
duration_s: 3
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: pll_no_lock, target: pll, start_s: 0}
criteria:
  firmware.boots: {min: 1, max: 1}
  firmware.boot_faults: {min: 32, max: 32}
  max_esc_us: {max: 0}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
