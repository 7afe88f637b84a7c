// SPDX-License-Identifier: MIT
// I2C v2 master per RM0091 26.4.8: NACK on an absent address sets NACKF then
// STOPF; a 6-byte auto-increment read returns the L3GD20's sample.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hil/l3gd20.hpp"
#include "hil/stm32f0_i2c.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::i2c;

namespace {
constexpr uint32_t kTiming400k = 0x00310309;  // RM0091 table 83, I2CCLK 8 MHz, Fm

struct I2cTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    bool irq = false;
    Stm32f0I2c i2c{"I2C1", sink, sched, bus, [this](bool l) { irq = l; }, [] { return uint64_t{8'000'000}; }};
    Time now = 0;
    void setup() {
        i2c.write(TIMINGR, 4, kTiming400k, now);
        i2c.write(CR1, 4, PE.bit(), now);
    }
    uint32_t isr() { return i2c.read(ISR, 4, now); }
    // Poll ISR until `flag`, advancing time in 1 us steps; returns false after 10 ms.
    bool wait(Field flag) {
        for (int i = 0; i < 10000; ++i, now += 1000) {
            sched.run_due(now);
            if (flag.on(isr())) return true;
        }
        return false;
    }
};
}  // namespace

TEST_F(I2cTest, SclPeriodFromTimingr) {
    setup();
    // (SCLL+1 + SCLH+1) * (PRESC+1) + 4 sync cycles = 18 cycles of 125 ns.
    EXPECT_EQ(i2c.scl_period(), 2250);
}

TEST_F(I2cTest, AbsentAddressNacksThenStops) {
    setup();
    i2c.write(CR2, 4, SADD.put(0, 0x50 << 1) | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    EXPECT_TRUE(BUSY.on(isr()));
    const Time start = now;
    ASSERT_TRUE(wait(NACKF)) << "no NACKF for an absent address";
    EXPECT_GE(now - start, 10 * i2c.scl_period()) << "NACK before START + 9 bits";
    EXPECT_FALSE(TXIS.on(isr())) << "TXIS must not be set after a NACK";
    ASSERT_TRUE(wait(STOPF)) << "the NACK must be followed by an automatic STOP";
    EXPECT_FALSE(BUSY.on(isr()));
    i2c.write(ICR, 4, NACKF.bit() | STOPF.bit(), now);
    EXPECT_EQ(isr() & (NACKF.bit() | STOPF.bit()), 0u);
}

TEST_F(I2cTest, SixByteAutoIncrementReadOfGyroSample) {
    SensorTruth truth;
    truth.rate_rad_s[0] = 1.0;   // 57.3 dps
    truth.rate_rad_s[1] = -0.5;
    truth.rate_rad_s[2] = 0.25;
    L3gd20Params p;
    for (auto &a : p.axis) a = {};  // no noise, no bias: exact counts
    L3gd20 gyro(sink, [&](Time) { return truth; }, p);
    bus.attach(0x6B, &gyro);
    setup();
    const auto write_reg = [&](uint8_t reg, uint8_t v) {
        i2c.write(CR2, 4, SADD.put(0, 0x6B << 1) | NBYTES.put(0, 2) | AUTOEND.bit() | START.bit(), now);
        ASSERT_TRUE(wait(TXIS));
        i2c.write(TXDR, 4, reg, now);
        ASSERT_TRUE(wait(TXIS));
        i2c.write(TXDR, 4, v, now);
        ASSERT_TRUE(wait(STOPF));
        i2c.write(ICR, 4, STOPF.bit(), now);
    };
    write_reg(l3gd20::CTRL_REG4, 0x90);  // BDU, 500 dps
    write_reg(l3gd20::CTRL_REG1, 0xAF);  // 380 Hz, power on
    now += 10'000'000;                   // several samples later
    i2c.write(CR2, 4, SADD.put(0, 0x6B << 1) | NBYTES.put(0, 1) | START.bit(), now);
    ASSERT_TRUE(wait(TXIS));
    i2c.write(TXDR, 4, l3gd20::OUT_X_L | l3gd20::kAutoIncrement, now);
    ASSERT_TRUE(wait(TC));
    i2c.write(CR2, 4, SADD.put(0, 0x6B << 1) | RD_WRN.bit() | NBYTES.put(0, 6) | AUTOEND.bit() | START.bit(), now);
    uint8_t b[6];
    for (auto &x : b) {
        ASSERT_TRUE(wait(RXNE));
        x = static_cast<uint8_t>(i2c.read(RXDR, 4, now));
    }
    ASSERT_TRUE(wait(STOPF));
    const auto axis = [&](int i) { return static_cast<int16_t>(b[2 * i] | b[2 * i + 1] << 8); };
    EXPECT_EQ(axis(0), static_cast<int16_t>(std::nearbyint(57.29577951308232 / 17.5e-3)));
    EXPECT_EQ(axis(1), static_cast<int16_t>(std::nearbyint(-0.5 * 57.29577951308232 / 17.5e-3)));
    EXPECT_EQ(axis(2), static_cast<int16_t>(std::nearbyint(0.25 * 57.29577951308232 / 17.5e-3)));
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST_F(I2cTest, BduHoldsOutputsUntilMsbRead) {
    SensorTruth truth;
    L3gd20Params p;
    for (auto &a : p.axis) a = {};
    L3gd20 gyro(sink, [&](Time) { return truth; }, p);
    gyro.start(0, false);
    gyro.write(0, l3gd20::CTRL_REG4);
    gyro.write(0, 0x80);  // BDU, 250 dps
    gyro.stop(0);
    gyro.start(0, false);
    gyro.write(0, l3gd20::CTRL_REG1);
    gyro.write(0, 0x0F);  // 95 Hz, on
    gyro.stop(0);
    truth.rate_rad_s[0] = 0.1;
    gyro.start(20'000'000, false);
    gyro.write(20'000'000, l3gd20::OUT_X_L);
    gyro.start(20'000'000, true);
    const uint8_t lo = gyro.read(20'000'000);  // LSB of sample n
    truth.rate_rad_s[0] = -0.1;                // the world changes; several ODR periods pass
    gyro.stop(20'000'000);
    gyro.start(60'000'000, false);
    gyro.write(60'000'000, l3gd20::OUT_X_H);
    gyro.start(60'000'000, true);
    const uint8_t hi = gyro.read(60'000'000);  // MSB must still belong to sample n
    const int16_t v = static_cast<int16_t>(lo | hi << 8);
    EXPECT_GT(v, 0) << "BDU: MSB came from a newer sample than the LSB";
}

TEST_F(I2cTest, SdaHeldLowDelaysStartAndKeepsBusy) {
    setup();
    const Time release = 1'000'000;  // SDA low for the first 1 ms
    bus.sda_low_until = [&](Time t) { return t < release ? release : t; };
    i2c.write(CR2, 4, SADD.put(0, 0x50 << 1) | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(NACKF)) << "the START must happen once SDA is released";
    EXPECT_GE(now, release + 10 * i2c.scl_period()) << "address phase before SDA was free";
    EXPECT_TRUE(BUSY.on(isr()));
}

// RM0091 26.7.7: BUSY is set when a START is detected and cleared by a STOP or PE = 0; a
// controller that is off sees no START.
TEST_F(I2cTest, AnotherMastersStartSetsBusyOnlyIfSeenWhileEnabled) {
    const Time first = 100'000, every = 115'000, stop = 1'000'000;
    bus.foreign_start = [&](Time t) { return t < first || t >= stop ? kNever : first + (t - first) / every * every; };
    now = 50'000;
    setup();  // PE set at 50 us, before the other master's first START
    EXPECT_FALSE(BUSY.on(isr()));
    now = 120'000;
    EXPECT_TRUE(BUSY.on(isr())) << "the START at 100 us was seen";
    i2c.write(CR1, 4, 0, now);  // software reset (26.4.5)
    i2c.write(CR1, 4, PE.bit(), now);
    EXPECT_FALSE(BUSY.on(isr())) << "PE = 0 clears BUSY, and the START before it is not seen again";
    now = 215'000;
    EXPECT_TRUE(BUSY.on(isr())) << "the repeated START at 215 us";
    now = stop;
    EXPECT_FALSE(BUSY.on(isr())) << "its STOP";
}

TEST_F(I2cTest, AStartMadeBeforeTheControllerWasEnabledIsNotSeen) {
    bus.foreign_start = [&](Time t) { return t < 1'000'000 ? Time{0} : kNever; };  // one START at 0, held 1 ms
    now = 10'000;
    setup();
    EXPECT_FALSE(BUSY.on(isr()));
}

TEST_F(I2cTest, StretchingTargetDelaysItsByte) {
    setup();
    struct Slow : I2cTarget {
        bool start(Time, bool) override { return true; }
        bool write(Time, uint8_t) override { return true; }
        uint8_t read(Time) override { return 0x42; }
        void stop(Time) override {}
        Time hold_scl_until(Time t) override { return std::max<Time>(t, 2'000'000); }
    } slow;
    bus.attach(0x10, &slow);
    i2c.write(CR2, 4, SADD.put(0, 0x10 << 1) | RD_WRN.bit() | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(RXNE));
    EXPECT_GE(now, 2'000'000 + 9 * i2c.scl_period()) << "the byte moved while SCL was held low";
    EXPECT_EQ(i2c.read(RXDR, 4, now), 0x42u);
}

namespace {
// A target that records what it is sent.
struct RecordingTarget : I2cTarget {
    int starts = 0;
    std::vector<uint8_t> got;
    bool start(Time, bool) override { ++starts; return true; }
    bool write(Time, uint8_t b) override { got.push_back(b); return true; }
    uint8_t read(Time) override { return static_cast<uint8_t>(got.size()); }
    void stop(Time) override {}
};
}  // namespace

TEST_F(I2cTest, ReloadCarriesA300ByteWriteAcrossTcr) {
    RecordingTarget dev;
    bus.attach(0x42, &dev);
    setup();
    i2c.write(CR2, 4, SADD.put(0, 0x42 << 1) | NBYTES.put(0, 255) | RELOAD.bit() | AUTOEND.bit() | START.bit(), now);
    for (int i = 0; i < 255; ++i) {
        ASSERT_TRUE(wait(TXIS)) << "byte " << i;
        i2c.write(TXDR, 4, static_cast<uint32_t>(i), now);
    }
    ASSERT_TRUE(wait(TCR)) << "after NBYTES bytes with RELOAD, TCR (RM0091 26.4.8)";
    EXPECT_FALSE(STOPF.on(isr())) << "AUTOEND has no effect while RELOAD is set";
    EXPECT_FALSE(TC.on(isr()));
    EXPECT_TRUE(BUSY.on(isr()));
    now += 1'000'000;  // the master stretches SCL for as long as software takes
    sched.run_due(now);
    EXPECT_EQ(dev.got.size(), 255u);
    i2c.write(CR2, 4, SADD.put(0, 0x42 << 1) | NBYTES.put(0, 45) | AUTOEND.bit(), now);  // last chunk
    EXPECT_FALSE(TCR.on(isr())) << "writing NBYTES clears TCR";
    for (int i = 255; i < 300; ++i) {
        ASSERT_TRUE(wait(TXIS)) << "byte " << i;
        i2c.write(TXDR, 4, static_cast<uint32_t>(i & 0xFF), now);
    }
    ASSERT_TRUE(wait(STOPF));
    EXPECT_EQ(dev.got.size(), 300u);
    EXPECT_EQ(dev.starts, 1) << "a reload is not a new START";
    EXPECT_EQ(dev.got[299], static_cast<uint8_t>(299 & 0xFF));
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST_F(I2cTest, TenBitAddressTakesHeaderAndSecondByte) {
    RecordingTarget dev, seven_bit;
    bus.attach10(0x2A5, &dev);
    bus.attach(0x52, &seven_bit);  // (0x2A5 >> 1) & 0x7F: must not answer a 10-bit address
    setup();
    const Time start = now;
    i2c.write(CR2, 4, SADD.put(0, 0x2A5) | ADD10.bit() | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(TXIS)) << "the 10-bit target must ACK";
    EXPECT_GE(now - start, 19 * i2c.scl_period()) << "START + header + address byte";
    i2c.write(TXDR, 4, 0x5A, now);
    ASSERT_TRUE(wait(STOPF));
    ASSERT_EQ(dev.got.size(), 1u);
    EXPECT_EQ(dev.got[0], 0x5A);
    EXPECT_EQ(seven_bit.starts, 0);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST_F(I2cTest, TenBitReadRepeatsTheHeaderUnlessHead10r) {
    RecordingTarget dev;
    bus.attach10(0x155, &dev);
    setup();
    Time start = now;
    i2c.write(CR2, 4, SADD.put(0, 0x155) | ADD10.bit() | RD_WRN.bit() | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(RXNE));
    const Time full = now - start;
    EXPECT_GE(full, (29 + 9) * i2c.scl_period()) << "header W, address, Sr, header R, then the data byte";
    i2c.read(RXDR, 4, now);
    ASSERT_TRUE(wait(STOPF));
    i2c.write(ICR, 4, STOPF.bit(), now);
    start = now;
    i2c.write(CR2, 4, SADD.put(0, 0x155) | ADD10.bit() | HEAD10R.bit() | RD_WRN.bit() | NBYTES.put(0, 1) | AUTOEND.bit() |
                          START.bit(), now);
    ASSERT_TRUE(wait(RXNE));
    EXPECT_LT(now - start, full - 15 * i2c.scl_period()) << "HEAD10R sends the read header only";
}

TEST_F(I2cTest, TenBitAddressWithNobodyNacks) {
    setup();
    i2c.write(CR2, 4, SADD.put(0, 0x3FF) | ADD10.bit() | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(NACKF));
    ASSERT_TRUE(wait(STOPF));
}

TEST_F(I2cTest, StretchPastTimeoutaIsABusTimeoutWithStop) {
    struct Stuck : I2cTarget {
        bool start(Time, bool) override { return true; }
        bool write(Time, uint8_t) override { return true; }
        uint8_t read(Time) override { return 0; }
        void stop(Time) override {}
        Time hold_scl_until(Time t) override { return t + 50'000'000; }  // 50 ms
    } stuck;
    bus.attach(0x10, &stuck);
    // tTIMEOUT = (TIMEOUTA + 1) x 2048 / 8 MHz: TIMEOUTA 97 -> 25.1 ms (SMBus's 25 ms)
    i2c.write(TIMEOUTR, 4, TIMEOUTA.put(0, 97), now);
    i2c.write(TIMEOUTR, 4, TIMEOUTA.put(0, 97) | TIMOUTEN.bit(), now);
    setup();
    i2c.write(CR2, 4, SADD.put(0, 0x10 << 1) | RD_WRN.bit() | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    const Time start = now;
    bool timed_out = false;
    for (int i = 0; i < 40000 && !timed_out; ++i, now += 1000) {
        sched.run_due(now);
        timed_out = TIMEOUT.on(isr());
    }
    ASSERT_TRUE(timed_out) << "no TIMEOUT although SCL stayed low for 50 ms";
    EXPECT_NEAR(static_cast<double>(now - start), 25.1e6 + 10 * 2250, 0.2e6);
    EXPECT_FALSE(RXNE.on(isr())) << "the stretched byte never arrived";
    ASSERT_TRUE(wait(STOPF)) << "a master-mode timeout sends a STOP (RM0091 26.4.14)";
}

TEST_F(I2cTest, SoftwareTooSlowForTxisTimesOutToo) {
    RecordingTarget dev;
    bus.attach(0x42, &dev);
    i2c.write(TIMEOUTR, 4, TIMEOUTA.put(0, 9) | TIMOUTEN.bit(), now);  // 2.56 ms
    setup();
    i2c.write(CR2, 4, SADD.put(0, 0x42 << 1) | NBYTES.put(0, 2) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(TXIS));
    now += 3'000'000;  // software never writes TXDR: the master holds SCL low
    sched.run_due(now);
    EXPECT_TRUE(TIMEOUT.on(isr()));
    ASSERT_TRUE(wait(STOPF));
    i2c.write(ICR, 4, TIMEOUT.bit() | STOPF.bit(), now);
    EXPECT_FALSE(TIMEOUT.on(isr()));
}

// RM0091 26.4.15: a disturbed bus. ARLO: lines released, START cleared, no STOP; the
// error interrupt with ERRIE. The disturbance lands on the second data byte.
TEST_F(I2cTest, ArbitrationLostReleasesTheBusWithoutStop) {
    setup();
    i2c.write(CR1, 4, PE.bit() | ERRIE.bit(), now);
    RecordingTarget t;
    bus.attach(0x10, &t);
    const Time hit = 55'000;  // in the second byte: address 0-22.5 us, bytes of 9 SCL periods of 2.25 us from 23 us
    bus.disturbance = [&](Time from, Time to) {
        return from <= hit && hit < to ? I2cBus::LineFault::arbitration_lost : I2cBus::LineFault::none;
    };
    i2c.write(CR2, 4, SADD.put(0, 0x10 << 1) | NBYTES.put(0, 3) | AUTOEND.bit() | START.bit(), now);
    for (int k = 0; k < 3 && !ARLO.on(isr()); ++k) {
        ASSERT_TRUE(wait(TXIS) || ARLO.on(isr()));
        if (!ARLO.on(isr())) i2c.write(TXDR, 4, 0xA0u + static_cast<uint32_t>(k), now);
    }
    ASSERT_TRUE(wait(ARLO)) << "no ARLO for a byte sent while SDA was pulled low";
    EXPECT_GE(now, hit);
    EXPECT_TRUE(irq) << "ERRIE: ARLO raises the I2C interrupt";
    EXPECT_FALSE(BUSY.on(isr())) << "SDA and SCL are released";
    EXPECT_FALSE(START.on(i2c.read(CR2, 4, now))) << "START cleared by hardware";
    now += 100'000;
    sched.run_due(now);
    EXPECT_FALSE(STOPF.on(isr())) << "the master sends no STOP after losing arbitration";
    EXPECT_EQ(t.got.size(), 1u) << "only the byte before the disturbance arrived";
    i2c.write(ICR, 4, ARLO.bit(), now);
    EXPECT_FALSE(ARLO.on(isr()));
    EXPECT_FALSE(irq);
}

TEST_F(I2cTest, MisplacedStartOrStopIsABusError) {
    setup();
    bus.disturbance = [](Time, Time) { return I2cBus::LineFault::bus_error; };
    i2c.write(CR2, 4, SADD.put(0, 0x50 << 1) | NBYTES.put(0, 1) | AUTOEND.bit() | START.bit(), now);
    ASSERT_TRUE(wait(BERR));
    EXPECT_FALSE(NACKF.on(isr())) << "the address phase never completed";
    EXPECT_FALSE(irq) << "no interrupt without ERRIE";
    EXPECT_FALSE(BUSY.on(isr()));
}
