# MCU fault: for 6 ms at 5 s every access to the sensors' I2C block (I2C1 on the paper rig) answers with a bus error, so the
# firmware takes a HardFault in the middle of a sensor read. Its fault handler must
# record the fault and reset the chip; the firmware must boot again, report the
# crash (FaultCrashReset in Boot, a FaultReport frame) and keep the motors safe.
# The crash record must be right: a HardFault (exception 3) with the stacked PC in
# flash, and a count of 2 (the reboot inside the window faults again); a HardFault
# vector that points elsewhere sends no report, a handler that misreads the frame fails
# the pattern. tests/crash_record.cmake checks that PC against the ELF's symbols.
name: hardfault_bus_error
labels: [fault, firmware]
rig: paper-450
duration_s: 7
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: bus_error, target: accel_bus, start_s: 5.0, end_s: 5.006}   # covers one period's reads
criteria:
  resets: {min: 1, max: 3}        # a reboot inside the window faults again at I2C init
  watchdog_resets: {max: 0}
  firmware.boots: {min: 2, max: 2}   # the reboots that fault before their Boot frame send none
  firmware.fault_reports: {min: 1, max: 1}
  firmware.boot_faults: {min: 64, max: 64}   # FaultCrashReset
  failsafe_latency_ms: {max: 6}
  events: {match: "fw_fault_report exception 3 pc 0x080[0-9A-F]{5} lr 0x080[0-9A-F]{5} xpsr 0x[0-9A-F]{8} count 2"}
