# The CRC unit on the catalogue's check values, and the L3GD20 on SPI2 as the
# STM32F072B-Discovery wires it (board stm32f072b-disco): WHO_AM_I, a 6-byte burst against the bias set here,
# and the byte time at BR 3 and 7 against TIM3. Image: build/test-images/spi_crc.elf.
name: spi_crc
description: CRC check values; the gyro on SPI2 with CS PC0; SPI byte time against TIM3
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: stm32f072b-disco
sensors: {gyro_bias_dps: [10, -20, 5], gyro_noise_density_dps_rtHz: 0}
duration_s: 0.2
criteria:
  console: {match: "PASS crc32_mpeg2_check\nPASS crc32_iso_hdlc_check\nPASS crc16_ibm3740_check\nPASS spi_gyro_who_am_i\nPASS spi_gyro_ctrl_reg1_written\n[^\n]*\nPASS spi_gyro_burst\n[^\n]*\nPASS spi_byte_time_br3\n[^\n]*\nPASS spi_byte_time_br7\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
