/* SPDX-License-Identifier: MIT */
/* ESC protocols at the pins, as the board's ESC decoders read them (tests/emulator/esc_frames.yaml):
 * TIM3 CH1 (PA6, AF1) sends DShot300-like frames by DMA, TIM2 CH2 (PA1, AF2) a OneShot125 pulse.
 * HSI 8 MHz, no PLL. TIM3: PSC 0, ARR 26, a 27-tick (3.375 us) bit, 1.25 % slower than DShot300's
 * 3.333 us; a 1 is CCR 20 (74 %), a 0 CCR 10 (37 %), both preloaded (OC1PE). The update DMA
 * request, TIM3_UP on DMA channel 3 (RM0091 table 30), with DCR DBA = CCR1 and DBL = 1 bursts
 * two half-words into CCR1 and CCR2 through DMAR at each update (18.3.17, 18.4.19-18.4.20).
 * Frames, 16 bits then two slots of CCR 0 (the line low): throttle 1046 with telemetry 0
 * (0x82C6), the same with a wrong CRC (0x82C7), 1046 with telemetry 1 (0x82D7), a frame cut to
 * 15 bits, and throttle 1048 (0x830B: the 12 bits 0x830, CRC 8 ^ 3 ^ 0 = 0xB). TIM2: PSC 0, ARR 7999
 * (1 kHz), CCR2 1500: a 187.5 us pulse, OneShot125's half throttle ((187.5 - 125) / 125). */
#include "testlib.h"

#define TIM3_DCR REG32(TIM3_BASE + 0x48)
#define TIM3_DMAR_ADDR (TIM3_BASE + 0x4C)
#define TIM3_CCMR2 REG32(TIM3_BASE + 0x1C)
#define TIM2_CCMR1 REG32(TIM2_BASE + 0x18)
#define TIM2_CCER REG32(TIM2_BASE + 0x20)
#define TIM2_CCR2 REG32(TIM2_BASE + 0x38)
#define TIM_DIER_UDE (1u << 8)
#define TIM_CCMR1_OC2PE (1u << 11)
#define TIM_CCMR1_OC2M_PWM1 (6u << 12)
#define TIM_CCER_CC2E (1u << 4)
#define DMA_CCR_PSIZE_16 (1u << 8)
#define DMA_CCR_MSIZE_16 (1u << 10)
#define ESC_DMA_CHANNEL 3u /* TIM3_UP */

enum { kBits = 16, kGap = 2, kSlots = kBits + kGap, kOne = 20, kZero = 10 };
static uint16_t slots[kSlots][2]; /* CCR1, CCR2 per update */

static uint16_t dshot_frame(uint16_t value, int telemetry) {
    const uint32_t v = ((uint32_t)(value & 0x7FFu) << 1) | (telemetry ? 1u : 0u);
    return (uint16_t)((v << 4) | ((v ^ (v >> 4) ^ (v >> 8)) & 0xFu));
}

/* Sends the top `bits` bits of `frame` on CH1 (CH2 stays low), then the gap; waits for the DMA. */
static int send(uint16_t frame, unsigned bits) {
    for (unsigned s = 0; s < kSlots; ++s) {
        slots[s][0] = s < bits ? (((frame >> (15u - s)) & 1u) ? kOne : kZero) : 0u;
        slots[s][1] = 0;
    }
    DMA_CCR(ESC_DMA_CHANNEL) = 0;
    DMA_IFCR = 0xFu << (4 * (ESC_DMA_CHANNEL - 1));
    DMA_CPAR(ESC_DMA_CHANNEL) = TIM3_DMAR_ADDR;
    DMA_CMAR(ESC_DMA_CHANNEL) = (uint32_t)(uintptr_t)slots;
    DMA_CNDTR(ESC_DMA_CHANNEL) = kSlots * 2u;
    DMA_CCR(ESC_DMA_CHANNEL) = DMA_CCR_DIR | DMA_CCR_MINC | DMA_CCR_PSIZE_16 | DMA_CCR_MSIZE_16 | DMA_CCR_EN;
    uint32_t n = 0;
    while (!(DMA_ISR & DMA_ISR_TCIF(ESC_DMA_CHANNEL)) && n < 100000u) ++n;
    return n < 100000u;
}

int main(void) {
    uart_init(8000000u);
    RCC_AHBENR |= RCC_AHBENR_IOPAEN | RCC_AHBENR_DMAEN;
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN | RCC_APB1ENR_TIM2EN;
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~((3u << 12) | (3u << 2))) | (2u << 12) | (2u << 2);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~((0xFu << 24) | (0xFu << 4))) | (1u << 24) | (2u << 4);

    /* OneShot125 on TIM2 CH2 */
    TIM2_PSC = 0;
    TIM2_ARR = 7999;
    TIM2_CCR2 = 1500;
    TIM2_CCMR1 = TIM_CCMR1_OC2M_PWM1 | TIM_CCMR1_OC2PE;
    TIM2_CCER = TIM_CCER_CC2E;
    TIM2_EGR = TIM_EGR_UG;
    TIM2_CR1 = TIM_CR1_ARPE | TIM_CR1_CEN;

    /* DShot bits on TIM3 CH1 (CH2 driven low alongside: the burst's second register) */
    TIM3_PSC = 0;
    TIM3_ARR = 26;
    TIM3_CCR1 = 0;
    TIM3_CCMR1 = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE | TIM_CCMR1_OC2M_PWM1 | TIM_CCMR1_OC2PE;
    TIM3_CCER = TIM_CCER_CC1E;
    TIM3_DCR = (1u << 8) | 13u; /* DBL = 1: two transfers; DBA = 13: CCR1 */
    TIM3_EGR = TIM_EGR_UG;
    TIM3_DIER = TIM_DIER_UDE;
    TIM3_CR1 = TIM_CR1_ARPE | TIM_CR1_CEN;

    int ok = send(dshot_frame(1046, 0), kBits);
    ok = send((uint16_t)(dshot_frame(1046, 0) ^ 1u), kBits) && ok; /* CRC 7 instead of 6 */
    ok = send(dshot_frame(1046, 1), kBits) && ok;
    ok = send(dshot_frame(1046, 0), kBits - 1u) && ok; /* 15 bits */
    ok = send(dshot_frame(1048, 0), kBits) && ok;
    report(ok && dshot_frame(1046, 0) == 0x82C6u && dshot_frame(1046, 1) == 0x82D7u && dshot_frame(1048, 0) == 0x830Bu,
           "esc_frames_sent", "a DMA transfer never completed");
    idle_forever();
}
