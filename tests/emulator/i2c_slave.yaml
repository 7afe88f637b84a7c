# I2C1 as a slave at 0x42 (RM0091 26.4.8) on a test image of ours (tests/firmware/i2c_slave.c),
# the bench the bus master: a transaction before the image routes PB6/PB7 (an event, nothing
# moves), a register read (write 02, repeated START, read 4) that the image stretches for 200 us
# before the first byte, a NACKed address, a register write, and a read-back of what was written.
# The image's 200 us start at ADDR, the address's 8th SCL pulse; the master waits from the end of
# the ACK pulse, 10 us later at 100 kHz: SCL is held 190 us and the image's own few instructions.
# Image: build/test-images/i2c_slave.elf.
name: i2c_slave
description: the bench as I2C master towards the firmware's slave address 0x42, with clock stretching
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.06
inputs:
  - {at_s: 0, i2c_master: i2c1, address: 0x42, read: 1}
  - {at_s: 0.01, i2c_master: i2c1, address: 0x42, write: [0x02], read: 4, bus_hz: 100000}
  - {at_s: 0.02, i2c_master: i2c1, address: 0x43, write: [0x01]}
  - {at_s: 0.03, i2c_master: i2c1, address: 0x42, write: [0x05, 0x5A, 0x5B], bus_hz: 400000}
  - {at_s: 0.04, i2c_master: i2c1, address: 0x42, write: [0x05], read: 2}
criteria:
  console: {match: "slave 0x42 ready\ntransaction 1: received 1, read\ntransaction 2: received 3, write\ntransaction 3: received 1, read\nPASS i2c_slave_addcode_0x42\nPASS i2c_slave_no_overrun\nPASS i2c_slave_register_write\nDONE\n", never: "FAIL"}
  events: {match: "i2c_master I2C1 0x42 not made: SCL/SDA are not routed to the bus's I2C pins\n(.*\n)*i2c_master I2C1 0x42 wrote 02 read A2 A3 A4 A5 \\(SCL stretched 19[0-9]\\.[0-9]+ us\\)\n(.*\n)*i2c_master I2C1 0x43 NACK on the address\n(.*\n)*i2c_master I2C1 0x42 wrote 05 5A 5B\n(.*\n)*i2c_master I2C1 0x42 wrote 05 read 5A 5B \\(SCL stretched 19[0-9]\\.[0-9]+ us\\)\n"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
