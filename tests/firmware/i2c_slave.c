/* SPDX-License-Identifier: MIT */
/* I2C1 as a slave (RM0091 26.4.8), the way a HAL-style polled slave serves a register map:
 * own address 0x42 in OAR1 (7-bit), clock stretching on (NOSTRETCH = 0). The master (the
 * bench, from the case's i2c_master inputs) writes a register number and reads from there, or
 * writes a register number and values. On ADDR the image checks ADDCODE and DIR (flushing TXDR
 * for a read, as HAL does), on RXNE it takes a byte, on TXIS it sends the next register, on
 * STOPF it prints what the transaction did. Before the first byte of each read it waits 200 us
 * (TIM3, 8 MHz), so the bench master has to respect the stretched SCL. The registers:
 * 0xA0 + n at n = 0..7. */
#include "testlib.h"

#define I2C1_OAR1 REG32(I2C1_BASE + 0x08)
#define I2C_OAR1_OA1EN (1u << 15)
#define I2C_ISR_TXE (1u << 0)
#define I2C_ISR_ADDR (1u << 3)
#define I2C_ISR_OVR (1u << 10)
#define I2C_ISR_DIR (1u << 16)
#define I2C_ISR_ADDCODE(isr) (((isr) >> 17) & 0x7Fu)
#define I2C_ICR_ADDRCF (1u << 3)
#define I2C_ICR_NACKCF (1u << 4)
#define I2C_ICR_STOPCF (1u << 5)
#define OWN_ADDRESS 0x42u
#define TRANSACTIONS 3u /* the case's transactions that address 0x42 */
#define STRETCH_TICKS 1600u /* 200 us of TIM3 at 8 MHz */

static uint8_t regs[8] = {0xA0, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5, 0xA6, 0xA7};

int main(void) {
    uart_init(8000000u);
    tim3_free_running();
    i2c1_init(); /* PB6/PB7 AF1 open drain, TIMINGR for 100 kHz from HSI, PE */
    I2C1_CR1 = 0;
    I2C1_OAR1 = 0;
    I2C1_OAR1 = I2C_OAR1_OA1EN | (OWN_ADDRESS << 1);
    I2C1_CR1 = 1u; /* PE */
    uart_puts("slave 0x42 ready\n");
    unsigned done = 0, bad_addcode = 0, overruns = 0;
    while (done < TRANSACTIONS) {
        unsigned written = 0, reg = 0;
        int reading = 0;
        uint32_t isr;
        /* One transaction: ADDR, the bytes, STOPF; the bench's master ends each one. */
        for (;;) {
            isr = I2C1_ISR;
            if (isr & I2C_ISR_ADDR) {
                if (I2C_ISR_ADDCODE(isr) != OWN_ADDRESS) ++bad_addcode;
                reading = (isr & I2C_ISR_DIR) != 0;
                if (reading) {
                    I2C1_ISR = I2C_ISR_TXE; /* flush what the last read's final TXIS left (26.4.8) */
                    const uint32_t t0 = TIM3_CNT;
                    while (((TIM3_CNT - t0) & 0xFFFFu) < STRETCH_TICKS) {
                    }
                }
                I2C1_ICR = I2C_ICR_ADDRCF;
            }
            if (isr & I2C_ISR_RXNE) {
                const uint8_t b = (uint8_t)I2C1_RXDR;
                if (written++ == 0) reg = b & 7u;
                else regs[reg++ & 7u] = b;
            }
            if (isr & I2C_ISR_TXIS) {
                I2C1_TXDR = regs[reg++ & 7u];
            }
            if (isr & I2C_ISR_OVR) ++overruns;
            if (isr & I2C_ISR_STOPF) {
                I2C1_ICR = I2C_ICR_STOPCF | I2C_ICR_NACKCF;
                break;
            }
        }
        ++done;
        uart_puts("transaction ");
        uart_putu(done);
        uart_puts(": received ");
        uart_putu(written);
        uart_puts(reading ? ", read" : ", write");
        uart_puts("\n");
    }
    report(bad_addcode == 0, "i2c_slave_addcode_0x42", "ADDCODE not the own address");
    report(overruns == 0, "i2c_slave_no_overrun", "OVR with clock stretching on");
    report(regs[5] == 0x5A && regs[6] == 0x5B, "i2c_slave_register_write", "registers 5, 6 not written");
    uart_puts("DONE\n");
    idle_forever();
}
