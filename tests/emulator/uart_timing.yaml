# A byte at 115200 baud (BRR 69 from 8 MHz) takes 10 bit times of virtual time, from TDR
# write to TC, measured by TIM3 at 1 MHz. Image: build/test-images/uart_timing.elf.
name: uart_timing
description: one USART byte is 10 bit times of virtual time
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.05
criteria:
  console: {match: "PASS uart_one_byte_is_ten_bit_times\nuart_ten_bytes_back_to_back took [0-9]+ us\nPASS uart_ten_bytes_back_to_back", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
