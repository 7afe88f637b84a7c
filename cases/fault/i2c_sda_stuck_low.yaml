# Bus fault: from 7 s something holds SDA low for 0.5 s, so the sensors' I2C master can make no
# START and stays BUSY. Every sensor read runs into the firmware's 2 ms deadline: the
# ESCs go to the safe pulse within a period, the master is reset each period, and
# control resumes when the line is released.
name: i2c_sda_stuck_low
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sda_low, target: accel_bus, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  deadline.missed_periods: {max: 0}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
