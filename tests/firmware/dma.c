/* SPDX-License-Identifier: MIT */
/* DMA1 per RM0091 section 10: a memory-to-memory copy (channel 1) and a
 * memory-to-USART1 transfer on channel 2 (the USART1_TX request, table 29):
 * the bytes reach the pin without the CPU writing TDR. */
#include "testlib.h"

static const char message[] = "PASS dma_usart_tx\n";
static uint32_t src_words[4] = {0x11223344u, 0x55667788u, 0x99AABBCCu, 0xDDEEFF00u};
static uint32_t dst_words[4];

static int wait_tc(unsigned ch) {
    for (uint32_t n = 0; n < 100000u; ++n)
        if (DMA_ISR & DMA_ISR_TCIF(ch)) return 1;
    return 0;
}

int main(void) {
    uart_init(8000000u);
    RCC_AHBENR |= RCC_AHBENR_DMAEN;

    /* Memory to memory, 32-bit, both addresses incrementing. */
    DMA_CPAR(1) = (uint32_t)src_words;
    DMA_CMAR(1) = (uint32_t)dst_words;
    DMA_CNDTR(1) = 4;
    DMA_CCR(1) = DMA_CCR_MEM2MEM | DMA_CCR_PINC | DMA_CCR_MINC | (2u << 8) | (2u << 10) | DMA_CCR_EN;
    int ok = wait_tc(1);
    for (int i = 0; i < 4; ++i) ok = ok && dst_words[i] == src_words[i];
    report(ok && DMA_CNDTR(1) == 0, "dma_mem2mem", "");
    DMA_IFCR = 0xFu;

    /* Memory to USART1_TDR, bytes, on the USART1_TX request. */
    for (uint32_t n = 0; n < 100000u && !(REG32(0x4001381Cu) & (1u << 6)); ++n) {
    } /* TC: the report above has left */
    DMA_CPAR(2) = USART1_TDR_ADDR;
    DMA_CMAR(2) = (uint32_t)message;
    DMA_CNDTR(2) = sizeof message - 1;
    DMA_CCR(2) = DMA_CCR_DIR | DMA_CCR_MINC | DMA_CCR_EN;
    USART1_CR3 |= USART_CR3_DMAT;
    if (!wait_tc(2)) uart_puts("FAIL dma_usart_tx: no transfer complete\n");
    idle_forever();
}
