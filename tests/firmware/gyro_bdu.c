/* SPDX-License-Identifier: MIT */
/* A 6-byte auto-increment read of the L3GD20 (datasheet DocID022116 5.1.1: sub-address
 * MSB set) returns the sample the case puts in, and block data update (CTRL_REG4 BDU,
 * 7.5) holds a half-read output: the high byte read long after the low byte belongs to
 * the same sample. The case sets a constant bias of [100, -50, 25] dps and no noise; from
 * 0.1 s a drift of 100 dps/s moves every sample on. 250 dps full scale: 8.75 mdps/digit. */
#include "testlib.h"

#define GYRO 0x6Bu
#define CTRL_REG1 0x20u
#define CTRL_REG4 0x23u
#define STATUS_REG 0x27u
#define OUT_X_L 0x28u
#define OUT_X_H 0x29u
#define AUTO_INCREMENT 0x80u
#define ON_760HZ 0xCFu /* DR 11, BW 00, PD, Z/Y/X enabled */
#define BDU 0x80u

static int16_t le16(const uint8_t *b) { return (int16_t)(b[0] | (b[1] << 8)); }
static int near(int v, int want) { return v >= want - 3 && v <= want + 3; }
static void spin(uint32_t n) {
    for (volatile uint32_t i = 0; i < n; ++i) {
    }
}

/* X read low byte first, then (after many samples) the high byte, then a fresh burst;
 * returns |burst - split| in counts. */
static int split_read_gap(void) {
    uint8_t lo = 0, hi = 0, burst[2] = {0, 0};
    i2c1_read(GYRO, OUT_X_L, &lo, 1);
    spin(600000u); /* about 125 ms: 95 samples at 760 Hz, 1400 counts of drift */
    i2c1_read(GYRO, OUT_X_H, &hi, 1);
    i2c1_read(GYRO, OUT_X_L | AUTO_INCREMENT, burst, 2);
    const int split = (int16_t)(lo | (hi << 8));
    const int gap = le16(burst) - split;
    return gap < 0 ? -gap : gap;
}

int main(void) {
    uart_init(8000000u);
    i2c1_init();
    uint8_t b[6] = {0};
    int ok = i2c1_write_reg(GYRO, CTRL_REG4, BDU) && i2c1_write_reg(GYRO, CTRL_REG1, ON_760HZ);
    report(ok, "gyro_configured", "no ACK");
    spin(5000u);
    uint8_t status = 0;
    i2c1_read(GYRO, STATUS_REG, &status, 1);
    report((status & 0x08u) != 0, "gyro_status_zyxda", "no new data");
    ok = i2c1_read(GYRO, OUT_X_L | AUTO_INCREMENT, b, 6);
    uint8_t after = 0; /* read at once: the next sample is 1.3 ms away, a report line 2 ms */
    i2c1_read(GYRO, STATUS_REG, &after, 1);
    const int x = le16(b), y = le16(b + 2), z = le16(b + 4);
    report(ok && near(x, 11429) && near(y, -5714) && near(z, 2857), "gyro_six_byte_read_is_the_sample",
           "X/Y/Z not 11429/-5714/2857 counts (100/-50/25 dps)");
    report(!(after & 0x08u), "gyro_read_clears_zyxda", "");
    int drifting = 0; /* wait for the drift (from 0.1 s): consecutive samples differ */
    for (uint32_t n = 0; n < 1000u && !drifting; ++n) {
        uint8_t s[2] = {0, 0};
        i2c1_read(GYRO, OUT_X_L | AUTO_INCREMENT, s, 2);
        drifting = le16(s) > 11429 + 100;
    }
    report(drifting, "gyro_drift_seen", "the case's sensor_drift never arrived");
    const int held = split_read_gap();
    report(held > 700, "gyro_bdu_holds_the_high_byte", "high byte from a later sample");
    i2c1_write_reg(GYRO, CTRL_REG4, 0);
    const int free_running = split_read_gap();
    report(free_running < 500, "gyro_without_bdu_the_high_byte_moves_on", "outputs held without BDU");
    uart_puts("done\n");
    idle_forever();
}
