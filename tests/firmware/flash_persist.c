/* SPDX-License-Identifier: MIT */
/* A flash page written by the image is still there after a software reset (RM0091 3.2.2
 * page erase, 3.2.1 half-word programming; 6.4.10 SFTRSTF). First boot: unlock, erase
 * page 62 (0x0801F000), program four half-words, check them, reset by SYSRESETREQ.
 * Second boot (SFTRSTF set): the words must read back. */
#include "testlib.h"

#define FLASH_KEYR REG32(0x40022004u)
#define FLASH_SR REG32(0x4002200Cu)
#define FLASH_CR REG32(0x40022010u)
#define FLASH_AR REG32(0x40022014u)
#define FLASH_SR_BSY (1u << 0)
#define FLASH_SR_PGERR (1u << 2)
#define FLASH_SR_WRPRTERR (1u << 4)
#define FLASH_SR_EOP (1u << 5)
#define FLASH_CR_PG (1u << 0)
#define FLASH_CR_PER (1u << 1)
#define FLASH_CR_STRT (1u << 6)
#define FLASH_CR_LOCK (1u << 7)
#define PAGE 0x0801F000u
#define RCC_CSR_SFTRSTF (1u << 28)
#define RCC_CSR_RMVF (1u << 24)
#define AIRCR_SYSRESETREQ (0x05FA0000u | (1u << 2))

static const uint16_t pattern[4] = {0xCAFEu, 0x1234u, 0x0000u, 0xA55Au};

static int wait_done(void) {
    for (uint32_t n = 0; n < 1000000u; ++n)
        if (!(FLASH_SR & FLASH_SR_BSY)) {
            const uint32_t sr = FLASH_SR;
            FLASH_SR = FLASH_SR_EOP | FLASH_SR_PGERR | FLASH_SR_WRPRTERR; /* rc_w1 */
            return (sr & FLASH_SR_EOP) && !(sr & (FLASH_SR_PGERR | FLASH_SR_WRPRTERR));
        }
    return 0;
}

static int pattern_present(void) {
    volatile const uint16_t *p = (volatile const uint16_t *)PAGE;
    for (int i = 0; i < 4; ++i)
        if (p[i] != pattern[i]) return 0;
    return 1;
}

int main(void) {
    uart_init(8000000u);
    if (RCC_CSR & RCC_CSR_SFTRSTF) {
        RCC_CSR |= RCC_CSR_RMVF;
        report(pattern_present(), "flash_page_survives_software_reset", "contents lost");
        idle_forever();
    }
    FLASH_KEYR = 0x45670123u;
    FLASH_KEYR = 0xCDEF89ABu;
    report(!(FLASH_CR & FLASH_CR_LOCK), "flash_unlocked_by_key_sequence", "");
    FLASH_CR = FLASH_CR_PER;
    FLASH_AR = PAGE;
    FLASH_CR = FLASH_CR_PER | FLASH_CR_STRT;
    int ok = wait_done();
    FLASH_CR = 0;
    report(ok && *(volatile const uint32_t *)PAGE == 0xFFFFFFFFu, "flash_page_erased", "");
    FLASH_CR = FLASH_CR_PG;
    for (int i = 0; i < 4 && ok; ++i) {
        ((volatile uint16_t *)PAGE)[i] = pattern[i];
        ok = wait_done();
    }
    FLASH_CR = FLASH_CR_LOCK;
    report(ok && pattern_present(), "flash_half_words_programmed", "");
    uart_puts("resetting\n");
    uart_wait(USART_ISR_TC); /* the line is out */
    SCB_AIRCR = AIRCR_SYSRESETREQ;
    for (;;) {
    }
}
