# A small campaign (ctest harness.campaign_*): gyro_absent's failsafe over 12 random
# fault windows, rigs and gyros. Its statistics must come out byte-identical from one run
# and from three shards merged, and match a percentile computed apart from the bench.
name: gyro_absent_matrix
labels: [campaign]
rig: paper-450
duration_s: 4
mode: cnf
params: {kp: 0.1, kdu: 0.01, kdd: 0.1, beta: 35, gamma: 0.7853982}
arm_at_s: 1.5
sensors: {gyro_bias_dps: [0.5, -0.3, 0.2]}
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: device_absent, target: gyro, start_s: 3.0, end_s: 3.3}
criteria:
  failsafe_latency_ms: {max: 12}   # 5 ms period + up to one I2C transaction
  recovery_ms: {max: 12}
  guest_errors: {max: 0}
matrix:
  draws: 12
  seed: 7
  vary:
    seed: {integers: [1, 1000000]}
    faults[0].start_s: {uniform: [2.5, 3.2]}
    faults[0].width_s: {uniform: [0.05, 0.4]}
    rig.mass_kg: {uniform: [0.9, 1.1], relative: true}
    rig.inertia_kg_m2: {uniform: [0.9, 1.1], relative: true}
    sensors.gyro_bias_dps[0]: {uniform: [-15, 15]}
    sensors.gyro_noise_density_dps_rtHz: {uniform: [0.015, 0.06]}
  metrics: [overshoot_pct, deadline.worst_latency_us]
  criteria:
    pass_fraction: {min: 1}
    failsafe_latency_ms: {p99: {max: 12}, p50: {max: 10}}
