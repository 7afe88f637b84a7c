// SPDX-License-Identifier: MIT
// Sensor data-ready pins: the L3GD20's DRDY/INT2 (datasheet DocID022116 7.4, I2_DRDY) and
// the LSM303DLHC accelerometer's INT1 with DRDY1 (DocID018771 7.1.3, H_LACTIVE in 7.1.6)
// rise at the chip's own ODR tick and fall when the sample is read.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "hil/l3gd20.hpp"
#include "hil/lsm303dlhc.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
void read_block(I2cTarget &dev, uint8_t first, unsigned n, Time t) {
    dev.start(t, false);
    dev.write(t, static_cast<uint8_t>(first | 0x80));  // auto-increment
    dev.start(t, true);
    for (unsigned i = 0; i < n; ++i) dev.read(t);
    dev.stop(t);
}
}  // namespace

TEST(SensorPins, GyroDrdyRisesAtEachOdrTickAndFallsWhenRead) {
    TestSink sink;
    Scheduler sched;
    L3gd20 gyro(sink, [](Time) { return SensorTruth{}; }, L3gd20Params{});
    std::vector<Edge> edges;
    gyro.attach_drdy(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(gyro, l3gd20::CTRL_REG3, l3gd20::I2_DRDY.bit(), 0);
    write_reg(gyro, l3gd20::CTRL_REG1, 0x8F, 0);  // 380 Hz, power on
    const Time period = 1'000'000'000 / 380;       // 2.632 ms
    run_until(sched, period + 10'000);
    ASSERT_EQ(edges.size(), 1u) << "DRDY must rise at the first sample";
    EXPECT_TRUE(edges[0].level);
    EXPECT_NEAR(static_cast<double>(edges[0].t), static_cast<double>(period), 2.0);
    read_block(gyro, l3gd20::OUT_X_L, 6, period + 20'000);
    ASSERT_EQ(edges.size(), 2u) << "reading all six output bytes must clear DRDY";
    EXPECT_FALSE(edges[1].level);
    run_until(sched, 2 * period + 10'000);
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_TRUE(edges[2].level);
    EXPECT_NEAR(static_cast<double>(edges[2].t), 2.0 * 1e9 / 380.0, 2.0);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(SensorPins, GyroWithoutI2DrdyLeavesThePinAndSchedulerAlone) {
    TestSink sink;
    Scheduler sched;
    L3gd20 gyro(sink, [](Time) { return SensorTruth{}; }, L3gd20Params{});
    std::vector<Edge> edges;
    gyro.attach_drdy(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(gyro, l3gd20::CTRL_REG1, 0x8F, 0);
    EXPECT_EQ(sched.next(), kNever) << "no ticks when the pin is not routed";
    run_until(sched, 10'000'000);
    EXPECT_TRUE(edges.empty());
}

TEST(SensorPins, GyroDrdyStaysHighWhileUnreadAcrossSamples) {
    TestSink sink;
    Scheduler sched;
    L3gd20 gyro(sink, [](Time) { return SensorTruth{}; }, L3gd20Params{});
    std::vector<Edge> edges;
    gyro.attach_drdy(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(gyro, l3gd20::CTRL_REG3, l3gd20::I2_DRDY.bit(), 0);
    write_reg(gyro, l3gd20::CTRL_REG1, 0xCF, 0);  // 760 Hz
    run_until(sched, 10'000'000);                 // seven samples, none read
    ASSERT_EQ(edges.size(), 1u) << "an unread sample keeps the line high: no new edge for EXTI";
    EXPECT_TRUE(edges[0].level);
}

TEST(SensorPins, AccelInt1ActiveLowWithHLactive) {
    TestSink sink;
    Scheduler sched;
    Lsm303Params params;
    Lsm303Accel accel(sink, [](Time) { return SensorTruth{}; }, params);
    std::vector<Edge> edges;
    accel.attach_int1(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(accel, lsm303::CTRL_REG6_A, lsm303::H_LACTIVE.bit(), 0);
    ASSERT_EQ(edges.size(), 1u) << "H_LACTIVE makes the idle level high";
    EXPECT_TRUE(edges[0].level);
    write_reg(accel, lsm303::CTRL_REG3_A, lsm303::I1_DRDY1.bit(), 0);
    write_reg(accel, lsm303::CTRL_REG1_A, 0x57, 0);  // 100 Hz, XYZ
    run_until(sched, 10'000'000 + 10'000);
    ASSERT_EQ(edges.size(), 2u);
    EXPECT_FALSE(edges[1].level) << "data ready drives the active-low line low";
    EXPECT_NEAR(static_cast<double>(edges[1].t), 10e6, 2.0);
    read_block(accel, lsm303::OUT_X_L_A, 6, 10'020'000);
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_TRUE(edges[2].level);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}
