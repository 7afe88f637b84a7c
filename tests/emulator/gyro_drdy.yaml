# The sensor data-ready chain on the emulator (tests/firmware/gyro_drdy.c): L3GD20 DRDY/INT2
# on PC1 -> SYSCFG EXTI multiplexer -> EXTI line 1 rising trigger -> NVIC line 5; the handler
# reads each sample. 500 ms must give 190 interrupts at the gyro's 380 Hz ODR.
# Image: build/test-images/gyro_drdy.elf, passed with --image.
name: gyro_drdy
description: gyro data-ready pin drives an EXTI interrupt at the sensor's ODR
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.8
criteria:
  console: {match: "PASS gyro_drdy_380hz", never: "FAIL", from_s: 0.0, to_s: 0.8}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
