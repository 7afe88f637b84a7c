# MCU fault that outlasts a reboot: for 0.5 s from 5 s every access to the sensors' I2C block is a bus error,
# so each reboot faults again at I2C init. Without a hold the firmware reset itself 180
# times in the window, every 2.8 ms, the ESC lines glitching at each reset. It must back
# off instead: after a second fault reset in a row it holds the ESCs at the safe pulse
# 10 ms before touching it again, doubling each time (20, 40, ... ms), so the window
# costs 7 resets; then it boots cleanly, reports the crash and stays disarmed.
name: hardfault_bus_error_lasting
labels: [fault, firmware]
rig: paper-450
duration_s: 8
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: bus_error, target: accel_bus, start_s: 5.0, end_s: 5.5}
criteria:
  resets: {min: 2, max: 10}          # 180 without the hold
  watchdog_resets: {max: 0}
  firmware.boots: {min: 2, max: 2}   # the reboots inside the window fault before their Boot frame
  firmware.fault_reports: {min: 1, max: 1}
  firmware.boot_faults: {min: 64, max: 64}   # FaultCrashReset
  failsafe_latency_ms: {max: 6}
