# MCU fault: a brown-out at 5 s (power-on reset, SRAM lost). The firmware must boot
# again with the POR flag (bit 3 of the reset flags = 8), no crash record, and keep the
# motors at the safe pulse: it is disarmed after a reset and nobody re-arms it.
name: brownout
labels: [fault, firmware]
rig: paper-450
duration_s: 7
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: mcu_reset, target: power, start_s: 5.0}
criteria:
  resets: {min: 1, max: 1}
  firmware.boots: {min: 2, max: 2}
  firmware.boot_reset_flags: {min: 8, max: 15}   # PORRSTF (and PINRSTF)
  firmware.fault_reports: {max: 0}
  failsafe_latency_ms: {max: 2}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
