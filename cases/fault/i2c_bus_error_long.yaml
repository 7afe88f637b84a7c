# Bus fault, widened: 0.5 s of glitches on the I2C lines from 7 s, so every transfer in
# the window ends in BERR. Each period's read fails and the motors are safe for it; the
# MCU must not reset (no HardFault, no watchdog) and control resumes with the first good
# read. The HardFault variant of a lasting bus fault is hardfault_bus_error_lasting.
name: i2c_bus_error_long
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_bus_error, target: accel_bus, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 7}
  recovery_ms: {max: 12}
  resets: {max: 0}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
