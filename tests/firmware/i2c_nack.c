/* SPDX-License-Identifier: MIT */
/* An absent I2C address (RM0091 26.4.8, "Master transmitter"): nobody acknowledges the
 * address byte, so NACKF is set; the master then sends a STOP by itself and STOPF
 * follows, after which the bus is free. ICR clears both. HSI 8 MHz, 100 kHz. */
#include "testlib.h"

#define ABSENT 0x50u
#define I2C_ICR_NACKCF (1u << 4)
#define I2C_ICR_STOPCF (1u << 5)

static uint32_t wait_isr(uint32_t flag) {
    uint32_t isr = 0;
    for (uint32_t n = 0; n < 100000u && !((isr = I2C1_ISR) & flag); ++n) {
    }
    return isr;
}

int main(void) {
    uart_init(8000000u);
    i2c1_init();
    I2C1_CR2 = (ABSENT << 1) | (1u << 16) | I2C_CR2_AUTOEND | I2C_CR2_START;
    const int busy = (I2C1_ISR & I2C_ISR_BUSY) != 0;
    /* Polled at full speed: a report line takes 2 ms on the UART, the whole transfer 0.1 ms. */
    uint32_t isr = wait_isr(I2C_ISR_NACKF);
    const uint32_t at_nack = isr;
    isr = wait_isr(I2C_ISR_STOPF);
    const uint32_t at_stop = isr;
    report(busy, "i2c_busy_once_started", "");
    report((at_nack & I2C_ISR_NACKF) != 0, "i2c_absent_address_sets_nackf", "");
    report(!(at_nack & I2C_ISR_STOPF), "i2c_nackf_comes_before_stopf", "STOPF already set with NACKF");
    report(!(at_nack & I2C_ISR_TXIS), "i2c_no_txis_after_nack", "");
    report((at_stop & I2C_ISR_STOPF) != 0, "i2c_stop_follows_the_nack", "");
    report(!(at_stop & I2C_ISR_BUSY), "i2c_bus_free_after_stop", "");
    I2C1_ICR = I2C_ICR_NACKCF | I2C_ICR_STOPCF;
    report(!(I2C1_ISR & (I2C_ISR_NACKF | I2C_ISR_STOPF)), "i2c_icr_clears_nackf_and_stopf", "");
    uart_puts("done\n");
    idle_forever();
}
