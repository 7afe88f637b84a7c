# Part of the 1000-instance fault campaign (issue 20 item 4; README "Campaigns"): 250 draws
# of the fault window, the rig within +-10 % of paper-450 (mass, inertia) and the gyro within
# the L3GD20 datasheet spread (DocID022116, table 4: zero-rate level +-15 dps at the firmware's
# 500 dps full scale, uniform per axis; rate noise density typically 0.03 dps/sqrt(Hz), no
# limit given: drawn from half to twice it). Not in the ordinary suite: hil suite cases/campaigns.
# The gyro reads 600 dps over the truth for 0.05-0.5 s from 3-8 s (beyond 95 % of full
# scale): the ESCs safe within a period, driven again with the first plausible sample, and
# the estimate held meanwhile.
name: gyro_bias_spike_campaign
labels: [campaign, fault]
rig: paper-450
duration_s: 10
mode: cnf
arm_at_s: 1.5
sensors: {gyro_bias_dps: [0.5, -0.3, 0.2]}
reference:
  - {type: step, at_s: 2.0, value_rad: 0.5}
faults:
  - {type: sensor_bias, target: gyro, start_s: 7.0, end_s: 7.3, value: 600}
criteria:
  failsafe_latency_ms: {max: 12}
  recovery_ms: {max: 12}
  steady_state_error_rad: {max: 0.02}
  resets: {max: 0}
  guest_errors: {max: 0}
matrix:
  draws: 250
  seed: 23
  vary:
    faults[0].start_s: {uniform: [3, 8]}
    faults[0].width_s: {uniform: [0.05, 0.5]}
    seed: {integers: [1, 4294967295]}                       # sensor noise
    rig.mass_kg: {uniform: [0.9, 1.1], relative: true}      # paper-450 +-10 %
    rig.inertia_kg_m2: {uniform: [0.9, 1.1], relative: true}
    sensors.gyro_bias_dps[0]: {uniform: [-15, 15]}          # L3GD20 zero-rate level at 500 dps
    sensors.gyro_bias_dps[1]: {uniform: [-15, 15]}
    sensors.gyro_bias_dps[2]: {uniform: [-15, 15]}
    sensors.gyro_noise_density_dps_rtHz: {uniform: [0.015, 0.06]}   # 0.5x to 2x its typical 0.03
  metrics: [max_esc_us, deadline.worst_latency_us]
  criteria:
    failsafe_latency_ms: {p99: {max: 12}}
    recovery_ms: {p99: {max: 12}}
