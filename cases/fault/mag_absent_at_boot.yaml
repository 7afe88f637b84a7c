# Bus fault on the magnetometer: it NACKs its address from power-up. Its identification
# registers stand for the LSM303DLHC package (the accelerometer has no WHO_AM_I), so the
# boot check fails: Boot carries FaultAccelId and FaultI2C (2 + 4 = 6), Arm at 1.5 s is
# accepted but the motors are never driven. A firmware that skipped the check would fly
# the step (max_esc_us about 1550). In flight the firmware never reads the
# magnetometer, so a magnetometer fault after boot has no reaction to judge.
name: mag_absent_at_boot
labels: [fault, firmware]
rig: paper-450
duration_s: 4
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: device_absent, target: mag, start_s: 0, end_s: 4}
criteria:
  firmware.boot_faults: {min: 6, max: 6}
  max_esc_us: {max: 1000}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
