# A 6-byte auto-increment read returns the L3GD20's sample, and BDU holds a half-read
# output (datasheet 5.1.1, 7.5). The gyro reads a constant bias (no noise) and, from
# 0.1 s, a drift of 100 dps/s, so that consecutive samples differ.
# Image: build/test-images/gyro_bdu.elf, passed with --image.
name: gyro_bdu
description: L3GD20 auto-increment read of a known sample; BDU holds the high byte
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.8
sensors:
  gyro_bias_dps: [100, -50, 25]
  gyro_noise_density_dps_rtHz: 0
faults:
  - {type: sensor_drift, target: gyro, start_s: 0.1, end_s: 0.8, value: 100}
criteria:
  console: {match: "PASS gyro_six_byte_read_is_the_sample\n[^$]*PASS gyro_bdu_holds_the_high_byte\nPASS gyro_without_bdu_the_high_byte_moves_on\ndone", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
