# Bus fault: from 7 s another master holds the sensors' I2C bus for 0.5 s, chaining its
# transfers by repeated STARTs. The MCU's I2C sees each START (BUSY, RM0091 26.7.7), so the
# firmware's sensor read finds the bus busy before it starts (BusBusy) and resets the master;
# it makes no START of its own while the bus is held; the ESCs go to the safe pulse within a
# period, and control resumes when the bus is released.
name: i2c_bus_held
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_bus_held, target: accel_bus, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 12}
  events: {never: "i2c I2C[12] (addr|START waits)", from_s: 7.0, to_s: 7.5}   # no START of its own while the bus is held
  recovery_ms: {max: 12}
  deadline.missed_periods: {max: 0}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
