# Bus fault at power-up: another master holds the sensors' I2C bus for the first 0.5 s,
# chaining its transfers by repeated STARTs. The firmware's sensor checks at boot find the
# bus BUSY (RM0091 26.7.7) and give up within their bounded wait: Boot carries FaultGyroId,
# FaultAccelId and FaultI2C (1 + 2 + 4 = 7), Arm at 1.5 s is accepted but the motors are
# never driven. (Just after PE is set the controller has seen no START yet, so the first
# transfer does start and waits for the bus: as on silicon, BUSY comes with the next START.)
name: i2c_bus_held_at_boot
labels: [fault, firmware]
rig: paper-450
duration_s: 3
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_bus_held, target: accel_bus, start_s: 0, end_s: 0.5}
criteria:
  firmware.boot_faults: {min: 7, max: 7}
  max_esc_us: {max: 1000}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
