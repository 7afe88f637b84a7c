/* SPDX-License-Identifier: MIT */
/* The ADC (RM0091 13) as a HAL user drives it, timed by TIM3 at 8 MHz (a clock of its own):
 * self-calibration (tCAL 83 cycles of the 14 MHz HSI14, which the ADC switches on by itself,
 * DS9826's ADC characteristics), VDDA from VREFINT and its factory value (RM0091 A.7.16), the die
 * temperature from TS_CAL1/TS_CAL2 (13.9), the conversion time at two sampling times and on
 * PCLK/4, a three-channel sequence in continuous mode into a circular DMA buffer, overrun,
 * the analog watchdog; then the board's analog inputs (tests/emulator/boards/paper-rig-vbat.yaml):
 * the 1.5 V reference on PA4, and the battery through its 1/11 divider on PA1, idle and after
 * the four ESCs on TIM3 have run at full throttle for 1.5 s (the pack sags with their current);
 * and eight conversions paced by TIM2's update TRGO at 1 kHz (13.6.1, TRG2) of the DAC's channel 2
 * on PA5 (14.5), into a one-shot DMA buffer. */
#include "testlib.h"

#define ADC_BASE 0x40012400u
#define ADC_ISR REG32(ADC_BASE + 0x00)
#define ADC_CR REG32(ADC_BASE + 0x08)
#define ADC_CFGR1 REG32(ADC_BASE + 0x0C)
#define ADC_CFGR2 REG32(ADC_BASE + 0x10)
#define ADC_SMPR REG32(ADC_BASE + 0x14)
#define ADC_TR REG32(ADC_BASE + 0x20)
#define ADC_CHSELR REG32(ADC_BASE + 0x28)
#define ADC_DR REG32(ADC_BASE + 0x40)
#define ADC_DR_ADDR (ADC_BASE + 0x40)
#define ADC_CCR REG32(ADC_BASE + 0x308)
#define ADC_ISR_ADRDY (1u << 0)
#define ADC_ISR_EOC (1u << 2)
#define ADC_ISR_EOSEQ (1u << 3)
#define ADC_ISR_OVR (1u << 4)
#define ADC_ISR_AWD (1u << 7)
#define ADC_CR_ADEN (1u << 0)
#define ADC_CR_ADDIS (1u << 1)
#define ADC_CR_ADSTART (1u << 2)
#define ADC_CR_ADSTP (1u << 4)
#define ADC_CR_ADCAL (1u << 31)
#define ADC_CFGR1_DMAEN (1u << 0)
#define ADC_CFGR1_DMACFG (1u << 1)
#define ADC_CFGR1_CONT (1u << 13)
#define ADC_CFGR1_AWDSGL (1u << 22)
#define ADC_CFGR1_AWDEN (1u << 23)
#define ADC_CFGR1_AWDCH(ch) ((uint32_t)(ch) << 26)
#define ADC_CFGR2_PCLK_DIV4 (2u << 30)
#define ADC_CCR_VREFEN (1u << 22)
#define ADC_CCR_TSEN (1u << 23)
#define RCC_APB2ENR_ADCEN (1u << 9)
/* System memory (DS9826 3.10.1, 3.10.2): factory values at VDDA = 3.3 V. */
#define TS_CAL1 (*(volatile uint16_t *)0x1FFFF7B8u)
#define VREFINT_CAL (*(volatile uint16_t *)0x1FFFF7BAu)
#define TS_CAL2 (*(volatile uint16_t *)0x1FFFF7C2u)
#define CH_PA1 1u
#define CH_TS 16u
#define CH_VREFINT 17u
#define SPINS 100000u

static int wait_flag(volatile uint32_t *reg, uint32_t mask, int level) {
    for (uint32_t n = 0; n < SPINS; ++n)
        if (((*reg & mask) != 0) == level) return 1;
    return 0;
}

static uint32_t ticks_since(uint32_t t0) { return (TIM3_CNT - t0) & 0xFFFFu; }

static void print_value(const char *name, uint32_t v) {
    uart_puts(name);
    uart_puts(" ");
    uart_putu(v);
    uart_puts("\n");
}

/* One software-started conversion of `channel`: flags cleared first, as HAL_ADC_Start does, then
 * polled as HAL_ADC_PollForConversion does. */
static uint32_t convert(uint32_t channel, int *ok) {
    ADC_CHSELR = 1u << channel;
    ADC_ISR = ADC_ISR_EOC | ADC_ISR_EOSEQ | ADC_ISR_OVR;
    ADC_CR = ADC_CR_ADSTART;
    *ok = *ok && wait_flag(&ADC_ISR, ADC_ISR_EOC, 1);
    return ADC_DR;
}

/* ADSTART to EOC of the pin channel in TIM3 ticks (1/8 us). */
static uint32_t conversion_ticks(uint32_t smp, int *ok) {
    ADC_SMPR = smp;
    ADC_CHSELR = 1u << CH_PA1;
    ADC_ISR = ADC_ISR_EOC | ADC_ISR_EOSEQ | ADC_ISR_OVR;
    const uint32_t t0 = TIM3_CNT;
    ADC_CR = ADC_CR_ADSTART;
    *ok = *ok && wait_flag(&ADC_ISR, ADC_ISR_EOC, 1);
    const uint32_t ticks = ticks_since(t0);
    (void)ADC_DR;
    return ticks;
}

static int enable(void) {
    ADC_ISR = ADC_ISR_ADRDY;
    ADC_CR = ADC_CR_ADEN;
    return wait_flag(&ADC_ISR, ADC_ISR_ADRDY, 1);
}

static int disable(void) {
    if (ADC_CR & ADC_CR_ADSTART) {
        ADC_CR = ADC_CR_ADSTP;
        if (!wait_flag(&ADC_CR, ADC_CR_ADSTART, 0)) return 0;
    }
    ADC_CR = ADC_CR_ADDIS;
    return wait_flag(&ADC_CR, ADC_CR_ADEN, 0);
}

int main(void) {
    uart_init(8000000u);
    tim3_free_running(); /* 8 MHz: one PCLK cycle a tick */
    RCC_APB2ENR |= RCC_APB2ENR_ADCEN;
    RCC_AHBENR |= RCC_AHBENR_IOPAEN | RCC_AHBENR_DMAEN;
    GPIO_MODER(GPIOA_BASE) |= 3u << (2 * CH_PA1); /* PA1 analog */

    /* Calibration: 83 cycles at 14 MHz = 5.9 us = 47 ticks, plus the polling loop's few. */
    uint32_t t0 = TIM3_CNT;
    ADC_CR = ADC_CR_ADCAL;
    int ok = wait_flag(&ADC_CR, ADC_CR_ADCAL, 0);
    const uint32_t cal_ticks = ticks_since(t0);
    const uint32_t calfact = ADC_DR & 0x7Fu;
    print_value("calibration_ticks", cal_ticks);
    report(ok && cal_ticks >= 47u && cal_ticks <= 56u && calfact != 0, "adc_calibration", "not 83 cycles of 14 MHz");

    report(enable(), "adc_ready", "ADRDY never rose");
    ADC_CCR = ADC_CCR_VREFEN | ADC_CCR_TSEN;
    ADC_SMPR = 7; /* 239.5 cycles: 17 us, above the 4 us VREFINT and the sensor need */

    /* VDDA = 3.3 V x VREFINT_CAL / VREFINT_DATA (RM0091 A.7.16), in mV. */
    ok = 1;
    const uint32_t vrefint = convert(CH_VREFINT, &ok);
    const uint32_t vdda_mv = vrefint ? 3300u * VREFINT_CAL / vrefint : 0;
    print_value("vdda_mv", vdda_mv);
    report(ok && vdda_mv >= 3280u && vdda_mv <= 3320u, "adc_vdda_from_vrefint", "VDDA not 3.3 V");

    /* T = 80 degC (TS_DATA x VDDA / 3.3 V - TS_CAL1) / (TS_CAL2 - TS_CAL1) + 30 degC, in m degC. */
    const int32_t ts = (int32_t)convert(CH_TS, &ok);
    const int32_t ts_at_33 = ts * (int32_t)vdda_mv / 3300;
    const int32_t mdeg = 80000 * (ts_at_33 - (int32_t)TS_CAL1) / ((int32_t)TS_CAL2 - (int32_t)TS_CAL1) + 30000;
    print_value("die_mdegc", (uint32_t)mdeg);
    report(ok && TS_CAL2 < TS_CAL1 && mdeg >= 20000 && mdeg <= 30000, "adc_temperature", "not the 25 degC die");

    /* tCONV = (239.5 + 12.5) / 14 MHz = 18 us = 144 ticks; (1.5 + 12.5) / 14 MHz = 1 us = 8 ticks. */
    const uint32_t slow = conversion_ticks(7, &ok), fast = conversion_ticks(0, &ok);
    print_value("conversion_ticks_smp7", slow);
    print_value("conversion_ticks_smp0", fast);
    report(ok && slow >= 144u && slow <= 150u && fast >= 8u && fast <= 14u, "adc_conversion_time", "not 252 and 14 cycles of 14 MHz");

    /* Three channels, ascending (PA1, the sensor, VREFINT), continuous, into a circular DMA buffer. */
    static volatile uint16_t buf[6];
    ADC_SMPR = 7;
    ADC_CHSELR = (1u << CH_PA1) | (1u << CH_TS) | (1u << CH_VREFINT);
    DMA_CPAR(1) = ADC_DR_ADDR;
    DMA_CMAR(1) = (uint32_t)buf;
    DMA_CNDTR(1) = 6;
    DMA_CCR(1) = (1u << 10) | (1u << 8) | DMA_CCR_MINC | DMA_CCR_CIRC | DMA_CCR_EN; /* 16-bit both sides */
    ADC_CFGR1 = ADC_CFGR1_DMAEN | ADC_CFGR1_DMACFG | ADC_CFGR1_CONT;
    ADC_CR = ADC_CR_ADSTART;
    ok = wait_flag(&DMA_ISR, DMA_ISR_TCIF(1), 1);
    DMA_IFCR = DMA_ISR_TCIF(1);
    ok = ok && wait_flag(&DMA_ISR, DMA_ISR_TCIF(1), 1); /* a second lap of the buffer */
    ok = ok && disable() && enable();
    DMA_CCR(1) = 0;
    print_value("pa1_mv", vdda_mv * buf[0] / 4096u);
    const int near = buf[2] + 1u >= vrefint && buf[2] <= vrefint + 1u && buf[5] + 1u >= vrefint && buf[5] <= vrefint + 1u;
    report(ok && near && buf[1] + 2u >= (uint32_t)ts && buf[1] <= (uint32_t)ts + 2u && !(ADC_ISR & ADC_ISR_OVR),
           "adc_dma_circular_sequence", "buffer not PA1, sensor, VREFINT twice");

    /* Continuous without reading DR: an overrun (13.7.2). */
    ADC_CFGR1 = ADC_CFGR1_CONT;
    ADC_SMPR = 0;
    ADC_CHSELR = 1u << CH_PA1;
    ADC_ISR = ADC_ISR_OVR | ADC_ISR_EOC;
    ADC_CR = ADC_CR_ADSTART;
    report(wait_flag(&ADC_ISR, ADC_ISR_OVR, 1), "adc_overrun", "OVR never set");
    ok = disable() && enable();

    /* The analog watchdog on VREFINT with HT below it (13.8). */
    ADC_CFGR1 = ADC_CFGR1_AWDEN | ADC_CFGR1_AWDSGL | ADC_CFGR1_AWDCH(CH_VREFINT);
    ADC_SMPR = 7;
    ADC_TR = 100u << 16;
    ADC_ISR = ADC_ISR_AWD;
    (void)convert(CH_VREFINT, &ok);
    report(ok && (ADC_ISR & ADC_ISR_AWD), "adc_analog_watchdog", "AWD not set above HT");

    /* On PCLK/4 (2 MHz at the reset clock): 252 cycles = 126 us = 1008 ticks. */
    ok = disable();
    ADC_CFGR1 = 0;
    ADC_CFGR2 = ADC_CFGR2_PCLK_DIV4;
    ok = ok && enable();
    const uint32_t sync = conversion_ticks(7, &ok);
    print_value("conversion_ticks_pclk4", sync);
    report(ok && sync >= 1008u && sync <= 1016u, "adc_pclk4_conversion_time", "not 252 cycles of PCLK/4");

    /* TIM2's update TRGO at 1 kHz starts each conversion of PA5, which DAC channel 2 drives at
     * 2000/4096 of VDDA: eight samples, the last 8 ms + 1 us after TIM2 starts = 64008 ticks. */
    ok = disable();
    ADC_CFGR2 = 0;
    ok = ok && enable();
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN | (1u << 29); /* DACEN */
    GPIO_MODER(GPIOA_BASE) |= 3u << (2 * 5);        /* PA5 analog: DAC_OUT2, ADC_IN5 */
    REG32(0x40007400u) = (1u << 16) | (1u << 17);   /* DAC_CR EN2, BOFF2 */
    REG32(0x40007414u) = 2000;                      /* DAC_DHR12R2 */
    static volatile uint16_t paced[8];
    DMA_CPAR(1) = ADC_DR_ADDR;
    DMA_CMAR(1) = (uint32_t)paced;
    DMA_CNDTR(1) = 8;
    DMA_IFCR = DMA_ISR_TCIF(1);
    DMA_CCR(1) = (1u << 10) | (1u << 8) | DMA_CCR_MINC | DMA_CCR_EN;
    TIM2_PSC = 7;
    TIM2_ARR = 999;
    TIM2_EGR = TIM_EGR_UG;
    REG32(TIM2_BASE + 0x04) = 2u << 4; /* CR2 MMS = update, after UG (a TRGO of its own) */
    ADC_SMPR = 0;
    ADC_CHSELR = 1u << 5;
    ADC_CFGR1 = ADC_CFGR1_DMAEN | (1u << 10) | (2u << 6); /* one-shot DMA, EXTEN rising, EXTSEL TRG2 */
    ADC_CR = ADC_CR_ADSTART;
    t0 = TIM3_CNT;
    TIM2_CR1 = TIM_CR1_CEN;
    for (uint32_t n = 0; n < 2000000u && !(DMA_ISR & DMA_ISR_TCIF(1)); ++n) {
    }
    const uint32_t paced_ticks = ticks_since(t0);
    TIM2_CR1 = 0;
    ok = ok && (DMA_ISR & DMA_ISR_TCIF(1)) && disable();
    DMA_CCR(1) = 0;
    ADC_CFGR1 = 0;
    int same = 1;
    for (int i = 0; i < 8; ++i) same = same && paced[i] >= 1999u && paced[i] <= 2000u;
    print_value("tim2_paced_ticks", paced_ticks);
    print_value("dac_pa5_code", paced[7]);
    report(ok && same && paced_ticks >= 64008u && paced_ticks <= 64030u, "adc_tim2_paced_dma_of_the_dac",
           "not eight readings of 2000 a millisecond apart");
    ok = enable();

    /* The board's sources, in mV of the VDDA measured above. */
    GPIO_MODER(GPIOA_BASE) |= 3u << (2 * 4); /* PA4 analog */
    ADC_SMPR = 7;
    const uint32_t ref_mv = vdda_mv * convert(4, &ok) / 4096u;
    print_value("pa4_mv", ref_mv);
    report(ok && ref_mv >= 1495u && ref_mv <= 1500u, "adc_fixed_source", "PA4 not the board's 1.5 V");
    const uint32_t idle_mv = vdda_mv * convert(CH_PA1, &ok) / 4096u;
    print_value("vbat_sense_idle_mv", idle_mv);
    /* ESCs at 2000 us every 2.5 ms on TIM3 CH1-4 (PA6, PA7, PB0, PB1, AF1), 1 MHz ticks. */
    RCC_AHBENR |= RCC_AHBENR_IOPBEN;
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0xFu << 12)) | (0xAu << 12);
    GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~0xFF000000u) | 0x11000000u;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~0xFu) | 0xAu;
    GPIO_AFRL(GPIOB_BASE) = (GPIO_AFRL(GPIOB_BASE) & ~0xFFu) | 0x11u;
    TIM3_CR1 = 0;
    TIM3_PSC = 7;
    TIM3_ARR = 2499;
    TIM3_CCMR1 = TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE | ((TIM_CCMR1_OC1M_PWM1 | TIM_CCMR1_OC1PE) << 8);
    REG32(TIM3_BASE + 0x1C) = TIM3_CCMR1; /* CCMR2: channels 3 and 4 alike */
    TIM3_CCR1 = 2000;
    REG32(TIM3_BASE + 0x38) = 2000;
    REG32(TIM3_BASE + 0x3C) = 2000;
    REG32(TIM3_BASE + 0x40) = 2000;
    TIM3_CCER = 0x1111u;
    TIM3_EGR = TIM_EGR_UG;
    TIM3_SR = 0;
    TIM3_CR1 = TIM_CR1_CEN | TIM_CR1_ARPE;
    for (uint32_t periods = 0; periods < 600u;) /* 1.5 s: six rotor time constants */
        if (TIM3_SR & TIM_SR_UIF) {
            TIM3_SR = 0;
            ++periods;
        }
    const uint32_t loaded_mv = vdda_mv * convert(CH_PA1, &ok) / 4096u;
    print_value("vbat_sense_full_throttle_mv", loaded_mv);
    /* 11.4 V open circuit / 11 = 1036 mV; at full thrust 4 x 9 A through 50 mOhm: 9.6 V, 873 mV. */
    report(ok && idle_mv >= 1030u && idle_mv <= 1040u && loaded_mv >= 865u && loaded_mv <= 880u, "adc_battery_sags_with_motor_current",
           "not 11.4 V idle and 9.6 V at full throttle through 1/11");
    uart_puts("DONE\n");
    idle_forever();
}
