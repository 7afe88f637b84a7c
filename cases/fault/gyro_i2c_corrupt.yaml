# Bus fault: for 0.5 s from 7 s every byte the gyro sends has bit 0 flipped (a disturbed
# SDA line, the bytes still acknowledged). Each transfer succeeds, so no I2C check sees
# it, and the rates read wrong by 256 LSB (4.5 dps) on each axis. Before the in-flight
# read-back the firmware flew on them: no failsafe at all. Now it reads the gyro's
# WHO_AM_I back after every other period's actuation; 0xD5 for 0xD4 gives the corruption
# away (FaultSensorCheck) and the ESCs go to the safe pulse from the next period, until
# a read-back is right again after the window.
name: gyro_i2c_corrupt
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_corrupt, target: gyro, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 17}   # the next gyro read-back (every 2nd period), then one period
  recovery_ms: {max: 17}
  deadline.missed_periods: {max: 0}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
