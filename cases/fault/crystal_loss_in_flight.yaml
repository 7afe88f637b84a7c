# MCU fault: the 8 MHz crystal stops 3 s into the flight. The firmware started on it and
# turned the clock security system on (RM0091 6.2.7), so the chip moves SYSCLK to HSI
# and raises the NMI; the handler restarts the PLL from HSI/2 at the same 48 MHz. The
# loop keeps its 5 ms period, the step response is unharmed, nothing resets, and every
# telemetry frame from then on carries FaultHse (bit 11 = 2048).
name: crystal_loss_in_flight
labels: [fault, firmware]
rig: paper-450
duration_s: 6
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: crystal_failure, target: hse, start_s: 3.0}
criteria:
  firmware.boot_faults: {min: 0, max: 0}
  firmware.last_faults: {min: 2048, max: 2048}
  resets: {max: 0}
  steady_state_error_rad: {max: 0.02}
  deadline.missed_periods: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
