# DMA1: a memory-to-memory copy, then a string sent to USART1 by channel 2 on the
# USART1_TX request, with no CPU write to TDR.
name: dma
labels: [emulator]
link: false
mode: off
arm_at_s: null
duration_s: 0.1
criteria:
  console: {match: "PASS dma_mem2mem\nPASS dma_usart_tx\n", never: "FAIL"}
  guest_errors: {max: 0}
  unmodelled_accesses: {max: 0}
