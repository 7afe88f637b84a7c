# MCU fault: the 8 MHz crystal does not start. The firmware must give up on it within
# its bounded wait, run the PLL from HSI/2 (the same 48 MHz), say so (FaultHse, bit 11
# = 2048, in Boot and every telemetry frame) and fly the case as usual.
name: crystal_failure
labels: [fault, firmware]
rig: paper-450
duration_s: 6
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: crystal_failure, target: hse, start_s: 0}
criteria:
  firmware.boot_faults: {min: 2048, max: 2048}
  steady_state_error_rad: {max: 0.02}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
