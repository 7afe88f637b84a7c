/* SPDX-License-Identifier: MIT */
/* A firmware that misbehaves the way a USB stack on the wrong board does: it polls
 * USB_ISTR (RM0091 30.6.2; USB stays unmodelled on the bench) for 5 s of virtual
 * time, timed by TIM2 at 1 kHz (PSC 7999 on the 8 MHz HSI, RM0091 18.4), then says
 * PASS with the number of polls. Every poll is one unmodelled access: the bench must
 * count them all and log them once, and stay fast and uncapped. */
#include "testlib.h"

#define USB_ISTR REG32(0x40005C44u)
#define USB_ISTR_RESET (1u << 10)

enum { kPollMs = 5000, kPollsPerTimerRead = 16 };

int main(void) {
    uart_init(8000000u);
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN;
    TIM2_PSC = 7999u;        /* 8 MHz / 8000: one count a millisecond */
    TIM2_ARR = 0xFFFFFFFFu;
    TIM2_EGR = TIM_EGR_UG;   /* load the prescaler now */
    TIM2_CR1 = TIM_CR1_CEN;
    uint32_t polls = 0, resets_seen = 0;
    while (TIM2_CNT < kPollMs) {  /* bounded by the timer: the wait ends whatever USB does */
        for (int i = 0; i < kPollsPerTimerRead; ++i, ++polls)
            if (USB_ISTR & USB_ISTR_RESET) ++resets_seen;
    }
    uart_puts("polls ");
    uart_putu(polls);
    uart_puts("\n");
    report(resets_seen == 0, "poll_unmodelled_5s", "USB_ISTR.RESET read as set from an unmodelled block");
    idle_forever();
}
