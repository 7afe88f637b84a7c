# Bus fault on the accelerometer: for 0.5 s from 7 s every byte it sends has bit 0
# flipped. The samples lose 16 mg here and there and still pass every transfer check;
# the firmware reads CTRL_REG1_A back every other period (0x76 for 0x77) and must hold
# the ESCs at the safe pulse (FaultSensorCheck) until the read-back is right again.
# Without the read-back nothing reacts: failsafe_latency_ms is never reached.
name: accel_i2c_corrupt
labels: [fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: i2c_corrupt, target: accel, start_s: 7.0, end_s: 7.5}
criteria:
  failsafe_latency_ms: {max: 17}
  recovery_ms: {max: 17}
  steady_state_error_rad: {max: 0.05}
  resets: {max: 0}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}   # and nothing the bench does not model
