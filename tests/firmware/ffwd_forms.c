/* SPDX-License-Identifier: MIT */
/* Polling loops for the fast-forward (emulator/overlay/hw/misc/hil_fastfwd.c): each waits
 * for SysTick ticks (1 kHz on the 8 MHz HSI) with a body that uses one family of Thumb
 * instructions on values loaded afresh every iteration (volatile), so every iteration ends
 * with the registers it began with: ALU and shifts with every flag; byte, half-word and
 * signed loads, register offsets; a call that pushes and pops (stores of what the stack
 * already holds); the libgcc divide; a flag-polling read of the I2C1 and GPIOA registers;
 * TIM3's update and compare flags polled while the counter runs (its SR holds only until the
 * next update or match, which the model computes rather than schedules).
 * The bench must give the same bundle with fast-forward on and off (ctest ffwd.*), and
 * skip most of the instructions. Each result is checked against the same computation made
 * once outside a loop. ARMv6-M ARM A6.7, B3.3. */
#include "testlib.h"

#define HSI_HZ 8000000u
#define GPIOA_IDR REG32(0x48000010u)
#define TIM3_CCR1 REG32(TIM3_BASE + 0x34)
#define TIM_SR_CC1IF (1u << 1)

static volatile uint32_t ticks;
void SysTick_Handler(void) { ++ticks; }

static volatile uint32_t words[4] = {0x9E3779B9u, 7u, 0x80000001u, 0x0000FFFFu};
static volatile uint8_t bytes[4] = {0x81u, 0x7Fu, 0x00u, 0xFFu};
static volatile uint16_t halves[4] = {0x8001u, 0x7FFFu, 0x1234u, 0xFFFFu};
static volatile uint32_t sink;

static uint32_t alu(uint32_t a, uint32_t b) {
    uint32_t r = (a << (b & 31u)) ^ (a >> (b & 7u)) ^ (uint32_t)((int32_t)a >> 5) ^ (a * b);
    r ^= (a & ~b) | (a ^ b);
    r += (a + b < a) ? 0x10u : 0x20u;                 /* carry out */
    r += ((int32_t)(a - b) < (int32_t)a) ? 1u : 2u;   /* signed compare, overflow */
    r ^= (a >> 31) ? ~a : -a;
    return r + ((r << 16) | (r >> 16));               /* rotate */
}

static uint32_t loads(unsigned i) {
    return (uint32_t)(int8_t)bytes[i & 3u] + bytes[(i + 1) & 3u] + (uint32_t)(int16_t)halves[i & 3u] +
           halves[(i + 2) & 3u] + words[i & 3u];
}

__attribute__((noinline)) static uint32_t pushes(uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    /* Enough live values that GCC saves r4-r7 and LR on the stack, and restores them. */
    uint32_t e = a * 3u + b, f = b * 5u + c, g = c * 7u + d, h = d * 9u + a;
    uint32_t i = e ^ f, j = g ^ h, k = e + g, l = f + h;
    return (i * j) ^ (k * l) ^ (e + f + g + h);
}

static uint32_t divide(uint32_t a, uint32_t b) { return a / (b | 1u) + a % (b | 3u); }

/* i2c: wait with a flag poll on I2C1_ISR (BUSY never rises: no transfer) and GPIOA_IDR. */
static uint32_t poll_regs(void) { return (I2C1_ISR & I2C_ISR_BUSY) | (GPIOA_IDR & 0x8000u); }

enum { kTicksPerLoop = 200 };

#define WAIT_WITH(expr)                                       \
    do {                                                      \
        const uint32_t start_ = ticks;                        \
        uint32_t v_;                                          \
        do {                                                  \
            v_ = (expr);                                      \
        } while (ticks - start_ < kTicksPerLoop && v_ != 1u); \
        sink = v_;                                            \
    } while (0)

int main(void) {
    uart_init(HSI_HZ);
    RCC_APB1ENR |= RCC_APB1ENR_I2C1EN;
    RCC_AHBENR |= RCC_AHBENR_IOPAEN;
    SYST_RVR = HSI_HZ / 1000u - 1u;
    SYST_CVR = 0;
    SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
    int ok = 1;
    const uint32_t t0 = ticks;

    WAIT_WITH(alu(words[0], words[1]));
    ok &= sink == alu(0x9E3779B9u, 7u);
    WAIT_WITH(alu(words[2], words[3]));
    ok &= sink == alu(0x80000001u, 0x0000FFFFu);
    WAIT_WITH(loads(words[1]));
    ok &= sink == loads(7u);
    WAIT_WITH(pushes(words[0], words[1], words[2], words[3]));
    ok &= sink == pushes(0x9E3779B9u, 7u, 0x80000001u, 0x0000FFFFu);
    WAIT_WITH(divide(words[0], words[1]));
    ok &= sink == divide(0x9E3779B9u, 7u);
    WAIT_WITH(poll_regs());
    ok &= sink == 0u;

    /* TIM3 at 1 MHz (PSC 7 on the 8 MHz HSI), a 5 ms update, CC1 matching 2 ms in: the
     * ticks at each flag are those of the counter's own schedule. */
    RCC_APB1ENR |= RCC_APB1ENR_TIM3EN;
    TIM3_PSC = 7u;
    TIM3_ARR = 4999u;
    TIM3_CCR1 = 2000u;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_SR = 0;
    TIM3_CR1 = TIM_CR1_CEN;
    uint32_t seen_cc = 0, tick_at_update[8];
    for (unsigned u = 0; u < 8; ++u) {
        while (!(TIM3_SR & TIM_SR_CC1IF)) {
        }
        ++seen_cc;
        TIM3_SR = ~TIM_SR_CC1IF;
        while (!(TIM3_SR & TIM_SR_UIF)) {
        }
        tick_at_update[u] = ticks;
        TIM3_SR = ~TIM_SR_UIF;
    }
    TIM3_CR1 = 0;
    ok &= seen_cc == 8u;
    for (unsigned u = 1; u < 8; ++u) ok &= tick_at_update[u] - tick_at_update[u - 1] >= 4u && tick_at_update[u] - tick_at_update[u - 1] <= 6u;

    const uint32_t elapsed = ticks - t0;
    uart_puts("ffwd_forms ticks ");
    uart_putu(elapsed);
    uart_puts("\n");
    report(ok && elapsed >= 6u * kTicksPerLoop + 40u && elapsed <= 6u * kTicksPerLoop + 48u, "ffwd_forms",
           "a loop's result differs from the same computation outside it, or the ticks are off");
    idle_forever();
}
