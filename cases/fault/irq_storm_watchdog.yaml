# MCU fault: the link USART's interrupt line (USART1 on the paper rig) is held active from 5 s (an interrupt storm);
# the main loop starves and stops refreshing the independent watchdog, which must
# reset the chip within its 80..100 ms window. The line is released at 5.3 s; the
# firmware boots again and its Boot frame carries the IWDG reset flag (bit 5 = 32).
name: irq_storm_watchdog
labels: [fault, firmware]
rig: paper-450
duration_s: 7
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: irq_stuck, target: link_usart, start_s: 5.0, end_s: 5.3}
criteria:
  watchdog_resets: {min: 1, max: 1}
  firmware.boot_reset_flags: {min: 32, max: 63}   # IWDGRSTF set (bit 29 of RCC_CSR)
  failsafe_latency_ms: {max: 110}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
