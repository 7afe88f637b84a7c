# USART2's frame formats on the chip (RM0091 27): 7N1, 7E1, 8E1 and 9N1 frame times against
# TIM3, half-duplex echoes with the parity bit in RDR, and from the bench (8N1 at 115200
# into PA3) character match, the receiver timeout and PE where the firmware's 8E1 meets the
# bench's 8N1. Reported on USART1. Image: build/test-images/usart_frames.elf.
name: usart_frames
description: USART2 parity, 9-bit, half-duplex, CMF, RTOF and a format mismatch, timed by TIM3
labels: [emulator]
link: false
mode: off
arm_at_s: null
board: stm32f072b-disco
duration_s: 0.12
serial_ports:
  usart2: {rx: PA3, tx: PA2, baud: 115200}
inputs:
  - {at_s: 0.05, usart: usart2, text: "ab\r"}
  - {at_s: 0.06, usart: usart2, bytes: [1]}
  - {at_s: 0.065, usart: usart2, bytes: [3]}
criteria:
  console:
    - {match: "PASS usart2_7n1_is_9_bits\n[^\n]*\nPASS usart2_7e1_is_10_bits\n[^\n]*\nPASS usart2_8e1_is_11_bits\n[^\n]*\nPASS usart2_9n1_is_11_bits\nPASS usart2_half_duplex_8e1\nPASS usart2_half_duplex_8o1\nPASS usart2_half_duplex_9n1\nPASS usart2_rx_bytes\nPASS usart2_cmf_on_add\nPASS usart2_no_rtof_between_bytes\n[^\n]*\nPASS usart2_rtof_after_20_bits\nPASS usart2_8n1_0x01_into_8e1\nPASS usart2_8n1_0x03_into_8e1_pe\n", never: "FAIL"}
    # what USART2 itself sent (uart2_tx.tsv): the 'A' (0x41) of each frame-time test, first
    - {usart: usart2, match: "^AAAA"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
