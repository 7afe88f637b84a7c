/* SPDX-License-Identifier: MIT */
/* The CRC unit (RM0091 7) on the CRC catalogue's check values of "123456789", and the
 * L3GD20 on SPI2 (RM0091 28, L3GD20 datasheet 5.2) wired as on the STM32F072B-Discovery
 * (SCK/MISO/MOSI PB13/PB14/PB15 AF0, CS PC0; the case sets gyro_bus: spi2): WHO_AM_I,
 * a 6-byte OUT_X_L..OUT_Z_H burst with the MS bit against the case's gyro bias, and the
 * byte time at two baud prescalers measured by TIM3 at 8 MHz, a clock of its own. */
#include "testlib.h"

#define CRC_BASE 0x40023000u
#define CRC_DR REG32(CRC_BASE + 0x00)
#define CRC_DR8 (*(volatile uint8_t *)(CRC_BASE + 0x00))
#define CRC_CR REG32(CRC_BASE + 0x08)
#define CRC_INIT REG32(CRC_BASE + 0x10)
#define CRC_POL REG32(CRC_BASE + 0x14)
#define CRC_CR_RESET (1u << 0)
#define CRC_CR_POLYSIZE_16 (1u << 3)
#define CRC_CR_REV_IN_BYTE (1u << 5)
#define CRC_CR_REV_OUT (1u << 7)
#define RCC_AHBENR_CRCEN (1u << 6)
#define RCC_AHBENR_IOPCEN (1u << 19)
#define RCC_APB1ENR_SPI2EN (1u << 14)

#define SPI2_BASE 0x40003800u
#define SPI2_CR1 REG32(SPI2_BASE + 0x00)
#define SPI2_CR2 REG32(SPI2_BASE + 0x04)
#define SPI2_SR REG32(SPI2_BASE + 0x08)
#define SPI2_DR8 (*(volatile uint8_t *)(SPI2_BASE + 0x0C))
#define SPI_CR1_CPHA (1u << 0)
#define SPI_CR1_CPOL (1u << 1)
#define SPI_CR1_MSTR (1u << 2)
#define SPI_CR1_BR(x) ((uint32_t)(x) << 3)
#define SPI_CR1_SPE (1u << 6)
#define SPI_CR1_SSI (1u << 8)
#define SPI_CR1_SSM (1u << 9)
#define SPI_CR2_DS_8BIT (7u << 8)
#define SPI_CR2_FRXTH (1u << 12)
#define SPI_SR_RXNE (1u << 0)
#define SPI_SR_TXE (1u << 1)
#define SPI_SR_BSY (1u << 7)
#define GPIOC_BASE 0x48000800u
#define GPIO_BSRR(b) REG32((b) + 0x18)
#define CS_PIN 0u
#define SPINS 200000u
#define PCLK_HZ 8000000u

static const char kCheck[] = "123456789";

static uint32_t crc_of_check(void) {
    for (int i = 0; i < 9; ++i) CRC_DR8 = (uint8_t)kCheck[i];
    return CRC_DR;
}

static void test_crc(void) {
    RCC_AHBENR |= RCC_AHBENR_CRCEN;
    /* Reset configuration: CRC-32/MPEG-2. */
    report(crc_of_check() == 0x0376E6E7u, "crc32_mpeg2_check", "not 0x0376E6E7");
    /* Bytes bit-reversed in, result reversed out, final XOR: CRC-32/ISO-HDLC. */
    CRC_CR = CRC_CR_REV_IN_BYTE | CRC_CR_REV_OUT | CRC_CR_RESET;
    report((crc_of_check() ^ 0xFFFFFFFFu) == 0xCBF43926u, "crc32_iso_hdlc_check", "not 0xCBF43926");
    /* POLYSIZE 16, POL 0x1021, INIT 0xFFFF: CRC-16/IBM-3740. */
    CRC_POL = 0x1021u;
    CRC_INIT = 0xFFFFu;
    CRC_CR = CRC_CR_POLYSIZE_16 | CRC_CR_RESET;
    report((crc_of_check() & 0xFFFFu) == 0x29B1u, "crc16_ibm3740_check", "not 0x29B1");
}

static void cs(int high) { GPIO_BSRR(GPIOC_BASE) = high ? (1u << CS_PIN) : (1u << (CS_PIN + 16)); }

static int wait_sr(uint32_t flag, int set) {
    for (uint32_t n = 0; n < SPINS; ++n)
        if (((SPI2_SR & flag) != 0) == set) return 1;
    return 0;
}

/* One transaction: n bytes out, n bytes in, full duplex; 0 on a timeout. */
static int spi_transfer(const uint8_t *out, uint8_t *in, unsigned n) {
    cs(0);
    unsigned sent = 0, got = 0;
    for (uint32_t spin = 0; got < n; ++spin) {
        if (spin > SPINS) { cs(1); return 0; }
        const uint32_t sr = SPI2_SR;
        if (sent < n && (sr & SPI_SR_TXE)) SPI2_DR8 = out[sent++];
        if (sr & SPI_SR_RXNE) in[got++] = SPI2_DR8;
    }
    const int idle = wait_sr(SPI_SR_BSY, 0);
    cs(1);
    return idle;
}

static void spi2_init(uint32_t br) {
    SPI2_CR1 = 0;
    SPI2_CR2 = SPI_CR2_DS_8BIT | SPI_CR2_FRXTH;
    /* Master, software NSS held high, mode 3 as the L3GD20 wants it. */
    SPI2_CR1 = SPI_CR1_MSTR | SPI_CR1_SSM | SPI_CR1_SSI | SPI_CR1_CPOL | SPI_CR1_CPHA | SPI_CR1_BR(br);
    SPI2_CR1 |= SPI_CR1_SPE;
}

static uint8_t gyro_read(uint8_t reg) {
    const uint8_t out[2] = {(uint8_t)(0x80u | reg), 0};
    uint8_t in[2] = {0, 0};
    spi_transfer(out, in, 2);
    return in[1];
}

static int in_range(int v, int lo, int hi) { return v >= lo && v <= hi; }

/* Sixteen back-to-back bytes at prescaler br: 16 * 8 * 2^(br+1) PCLK cycles (RM0091 28.9.1),
 * from the first DR write until BSY falls, in TIM3 ticks of 1/8 us. */
static void test_byte_time(uint32_t br, const char *name) {
    spi2_init(br);
    uint8_t out[16], in[16];
    for (int i = 0; i < 16; ++i) out[i] = (uint8_t)(0x80u | 0x0Fu);  /* repeated WHO_AM_I reads, harmless */
    const uint32_t expected = 16u * 8u * (2u << br);  /* PCLK cycles = TIM3 ticks (both 8 MHz) */
    const uint32_t t0 = TIM3_CNT;
    const int ok = spi_transfer(out, in, 16);
    const uint32_t ticks = (TIM3_CNT - t0) & 0xFFFFu;
    uart_puts(name);
    uart_puts(" ticks ");
    uart_putu(ticks);
    uart_puts(" expected ");
    uart_putu(expected);
    uart_puts("\n");
    /* The loop around the transfer costs a few instructions at each end: 1 % + 2 us. */
    report(ok && ticks >= expected && ticks <= expected + expected / 100u + 16u, name, "not 8 SCK periods a byte");
}

int main(void) {
    uart_init(PCLK_HZ);
    tim3_free_running(); /* 8 MHz: one PCLK cycle a tick */

    test_crc();

    RCC_AHBENR |= RCC_AHBENR_IOPBEN | RCC_AHBENR_IOPCEN;
    RCC_APB1ENR |= RCC_APB1ENR_SPI2EN;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~(0x3Fu << 26)) | (0x2Au << 26); /* PB13-15 AF0 */
    cs(1);
    GPIO_MODER(GPIOC_BASE) = (GPIO_MODER(GPIOC_BASE) & ~3u) | 1u; /* PC0 output, high */
    spi2_init(3);  /* 1 MHz */

    const uint8_t who = gyro_read(0x0F);
    report(who == 0xD4, "spi_gyro_who_am_i", "not 0xD4");

    const uint8_t power_on[2] = {0x20, 0x0F};  /* CTRL_REG1: normal mode, X/Y/Z, 95 Hz */
    uint8_t ignore[7];
    spi_transfer(power_on, ignore, 2);
    report(gyro_read(0x20) == 0x0F, "spi_gyro_ctrl_reg1_written", "CTRL_REG1 did not take the write");
    int ready = 0;
    for (uint32_t n = 0; n < 100000u && !ready; ++n) ready = (gyro_read(0x27) & 0x08u) != 0;  /* STATUS ZYXDA */
    const uint8_t burst[7] = {0x80 | 0x40 | 0x28, 0, 0, 0, 0, 0, 0};  /* read, MS: OUT_X_L.. */
    uint8_t data[7] = {0};
    const int ok = ready && spi_transfer(burst, data, 7);
    const int x = (int16_t)(data[1] | (data[2] << 8)), y = (int16_t)(data[3] | (data[4] << 8)),
              z = (int16_t)(data[5] | (data[6] << 8));
    uart_puts("gyro counts ");
    uart_putu((uint32_t)(x + 32768));
    uart_puts(" ");
    uart_putu((uint32_t)(y + 32768));
    uart_puts(" ");
    uart_putu((uint32_t)(z + 32768));
    uart_puts(" (+32768)\n");
    /* The case's bias 10, -20, 5 dps at 8.75 mdps/digit (datasheet table 4): 1143, -2286, 571. */
    report(ok && in_range(x, 1133, 1153) && in_range(y, -2296, -2276) && in_range(z, 561, 581), "spi_gyro_burst",
           "OUT_X..OUT_Z not the case's bias");

    test_byte_time(3, "spi_byte_time_br3");
    test_byte_time(7, "spi_byte_time_br7");
    idle_forever();
}
