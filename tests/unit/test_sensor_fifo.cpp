// SPDX-License-Identifier: MIT
// Sensor FIFOs and the gyro's high-pass filter: the L3GD20's 32-level FIFO (DocID022116 4.2,
// 7.16-7.17) in FIFO and stream mode, its INT2 watermark/overrun routing (7.4) and its
// high-pass filter in normal and reference mode (7.3, tables 26-27); the LSM303DLHC
// accelerometer's FIFO (DocID018771 7.1, FIFO_CTRL_REG_A, FIFO_SRC_REG_A) and INT1 routing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hil/l3gd20.hpp"
#include "hil/lsm303dlhc.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr double kRadToDeg = 57.29577951308232;
constexpr double kGyroOdr = 95.0;    // CTRL_REG1 DR 00
constexpr double kAccelOdr = 100.0;  // CTRL_REG1_A ODR 0101
constexpr uint8_t kGyroOn95Hz = 0x0F;
constexpr uint8_t kAccelOn100Hz = 0x57;
constexpr double kGyroDpsPerDigit = 8.75e-3;  // 250 dps (table 4)
constexpr double kAccelGPerDigit = 4e-3;      // +-2 g, normal (10-bit) mode (table 3)

std::vector<uint8_t> read_block(I2cTarget &dev, uint8_t first, unsigned n, Time t) {
    dev.start(t, false);
    dev.write(t, static_cast<uint8_t>(first | 0x80));  // auto-increment
    dev.start(t, true);
    std::vector<uint8_t> bytes;
    for (unsigned i = 0; i < n; ++i) bytes.push_back(dev.read(t));
    dev.stop(t);
    return bytes;
}
uint8_t read_reg(I2cTarget &dev, uint8_t reg, Time t) { return read_block(dev, reg, 1, t)[0]; }
struct Set {
    int16_t x, y, z;
};
Set to_set(const std::vector<uint8_t> &b, size_t at = 0) {  // little-endian (BLE 0)
    auto le = [&](size_t i) { return static_cast<int16_t>(b[at + i] | (b[at + i + 1] << 8)); };
    return {le(0), le(2), le(4)};
}
Set read_set(I2cTarget &dev, uint8_t out_x_l, Time t) { return to_set(read_block(dev, out_x_l, 6, t)); }

// Halfway between sample n and n+1: clear of the sample instants.
Time after_sample(double n, double odr) { return static_cast<Time>((n + 0.5) / odr * 1e9); }
Time at_sample(double n, double odr) { return static_cast<Time>(std::ceil(n / odr * 1e9)); }

// A truth that tells samples apart: sample n of the gyro reads X = 10n, Y = -10n, Z = 1000 + n counts.
SensorTruth gyro_ramp(Time t) {
    const double n = std::round(to_seconds(t) * kGyroOdr);
    SensorTruth s;
    s.rate_rad_s[0] = 10.0 * n * kGyroDpsPerDigit / kRadToDeg;
    s.rate_rad_s[1] = -10.0 * n * kGyroDpsPerDigit / kRadToDeg;
    s.rate_rad_s[2] = (1000.0 + n) * kGyroDpsPerDigit / kRadToDeg;
    return s;
}
// Sample n of the accelerometer reads X = n, Y = -n, Z = 100 + n counts (left-justified by 6 bits).
SensorTruth accel_ramp(Time t) {
    const double n = std::round(to_seconds(t) * kAccelOdr);
    SensorTruth s;
    s.specific_force_m_s2[0] = n * kAccelGPerDigit * 9.80665;
    s.specific_force_m_s2[1] = -n * kAccelGPerDigit * 9.80665;
    s.specific_force_m_s2[2] = (100.0 + n) * kAccelGPerDigit * 9.80665;
    return s;
}
Set gyro_sample(int n) {
    return {static_cast<int16_t>(10 * n), static_cast<int16_t>(-10 * n), static_cast<int16_t>(1000 + n)};
}
Set accel_sample(int n) {
    return {static_cast<int16_t>(n * 64), static_cast<int16_t>(-n * 64), static_cast<int16_t>((100 + n) * 64)};
}

L3gd20Params noiseless_gyro() {
    L3gd20Params p;
    for (auto &a : p.axis) a = AxisErrorModel{};
    return p;
}
Lsm303Params noiseless_accel() {
    Lsm303Params p;
    for (auto &a : p.accel) a = AxisErrorModel{};
    return p;
}

uint8_t gyro_fifo_ctrl(unsigned mode, unsigned watermark = 0) {
    return static_cast<uint8_t>(l3gd20::FM.put(l3gd20::WTM.put(0, watermark), mode));
}
uint8_t gyro_high_pass(unsigned mode, unsigned hpcf = 0) {
    return static_cast<uint8_t>(l3gd20::HPM.put(l3gd20::HPCF.put(0, hpcf), mode));
}
// FIFO on in `mode` (FM) before power-on at t = 0, so the FIFO takes sample 1 onwards.
void gyro_fifo_on(L3gd20 &gyro, unsigned mode, unsigned watermark) {
    write_reg(gyro, l3gd20::CTRL_REG5, l3gd20::FIFO_EN.bit(), 0);
    write_reg(gyro, l3gd20::FIFO_CTRL_REG, gyro_fifo_ctrl(mode, watermark), 0);
    write_reg(gyro, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
}
void accel_fifo_on(Lsm303Accel &accel, unsigned mode, unsigned threshold) {
    write_reg(accel, lsm303::CTRL_REG5_A, lsm303::FIFO_EN.bit(), 0);
    write_reg(accel, lsm303::FIFO_CTRL_REG_A, static_cast<uint8_t>(lsm303::FM.put(lsm303::FTH.put(0, threshold), mode)),
              0);
    write_reg(accel, lsm303::CTRL_REG1_A, kAccelOn100Hz, 0);
}

void expect_set(const Set &got, const Set &want, const char *what, int n) {
    EXPECT_EQ(got.x, want.x) << what << " set " << n << " X";
    EXPECT_EQ(got.y, want.y) << what << " set " << n << " Y";
    EXPECT_EQ(got.z, want.z) << what << " set " << n << " Z";
}
}  // namespace

TEST(GyroFifo, FifoModeFillsThirtyTwoSetsSetsOverrunAndStops) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    gyro_fifo_on(gyro, l3gd20::kFmFifo, 16);
    const uint8_t src = read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(40, kGyroOdr));  // 40 samples converted
    EXPECT_TRUE(StFifo::OVRN.on(src)) << "32 sets stored is 'completely filled': FIFO_SRC_REG 0x" << std::hex
                                      << int(src);
    EXPECT_FALSE(StFifo::EMPTY.on(src));
    EXPECT_EQ(StFifo::FSS.get(src), 31u) << "five FSS bits saturate at 31 with OVRN";
    // One 192-byte burst reads all 32 levels: the address rolls back from OUT_Z_H to OUT_X_L (4.2.6).
    const std::vector<uint8_t> all = read_block(gyro, l3gd20::OUT_X_L, 6 * StFifo::kSlots, after_sample(40, kGyroOdr));
    for (unsigned k = 0; k < StFifo::kSlots; ++k)
        expect_set(to_set(all, 6 * k), gyro_sample(static_cast<int>(k) + 1),
                   "FIFO mode keeps the first 32:", static_cast<int>(k));
    EXPECT_EQ(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(40, kGyroOdr)), StFifo::EMPTY.bit());
    // Stopped: no more sets until the mode passes through bypass.
    EXPECT_EQ(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(60, kGyroOdr)), StFifo::EMPTY.bit())
        << "FIFO mode must stop collecting once full (4.2.2)";
    write_reg(gyro, l3gd20::FIFO_CTRL_REG, gyro_fifo_ctrl(l3gd20::kFmBypass), after_sample(60, kGyroOdr));
    write_reg(gyro, l3gd20::FIFO_CTRL_REG, gyro_fifo_ctrl(l3gd20::kFmFifo), after_sample(60, kGyroOdr));
    EXPECT_EQ(StFifo::FSS.get(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(65, kGyroOdr))), 5u);
    expect_set(read_set(gyro, l3gd20::OUT_X_L, after_sample(65, kGyroOdr)), gyro_sample(61), "after restart, first", 0);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroFifo, StreamModeKeepsTheNewestThirtyTwo) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    gyro_fifo_on(gyro, l3gd20::kFmStream, 0);
    const Time t = after_sample(50, kGyroOdr);
    const uint8_t src = read_reg(gyro, l3gd20::FIFO_SRC_REG, t);
    EXPECT_TRUE(StFifo::OVRN.on(src));
    EXPECT_EQ(StFifo::FSS.get(src), 31u);
    for (int k = 0; k < 32; ++k)  // one transaction per set: each read of OUT_Z_H retires the oldest
        expect_set(read_set(gyro, l3gd20::OUT_X_L, t), gyro_sample(19 + k), "stream keeps samples 19..50:", k);
    EXPECT_TRUE(StFifo::EMPTY.on(read_reg(gyro, l3gd20::FIFO_SRC_REG, t)));
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroFifo, FssCountsUnreadSetsAndReadsPopInOrder) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    gyro_fifo_on(gyro, l3gd20::kFmFifo, 0);
    EXPECT_TRUE(StFifo::EMPTY.on(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(0, kGyroOdr))));
    for (unsigned n = 1; n <= 10; ++n)
        EXPECT_EQ(StFifo::FSS.get(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(n, kGyroOdr))), n)
            << "after sample " << n;
    for (int k = 1; k <= 3; ++k)
        expect_set(read_set(gyro, l3gd20::OUT_X_L, after_sample(10, kGyroOdr)), gyro_sample(k), "pop", k);
    EXPECT_EQ(StFifo::FSS.get(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(10, kGyroOdr))), 7u);
    EXPECT_EQ(StFifo::FSS.get(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(12, kGyroOdr))), 9u);
    expect_set(read_set(gyro, l3gd20::OUT_X_L, after_sample(12, kGyroOdr)), gyro_sample(4), "pop after refill", 4);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroFifo, WatermarkFlagAndInt2PinAtWtm) {
    TestSink sink;
    Scheduler sched;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    std::vector<Edge> edges;
    gyro.attach_drdy(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(gyro, l3gd20::CTRL_REG3, l3gd20::I2_WTM.bit(), 0);
    gyro_fifo_on(gyro, l3gd20::kFmFifo, 10);
    run_until(sched, after_sample(9, kGyroOdr));
    EXPECT_TRUE(edges.empty()) << "9 sets are below WTM 10";
    EXPECT_FALSE(StFifo::WTM.on(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(9, kGyroOdr))));
    run_until(sched, after_sample(10, kGyroOdr));
    ASSERT_EQ(edges.size(), 1u) << "INT2 must rise when the FIFO reaches WTM (7.4 I2_WTM, 7.17 WTM)";
    EXPECT_TRUE(edges[0].level);
    EXPECT_NEAR(static_cast<double>(edges[0].t), 10e9 / kGyroOdr, 2.0) << "at the 10th sample";
    EXPECT_TRUE(StFifo::WTM.on(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(10, kGyroOdr))));
    read_set(gyro, l3gd20::OUT_X_L, after_sample(10, kGyroOdr));
    ASSERT_EQ(edges.size(), 2u) << "reading one set leaves 9, below WTM";
    EXPECT_FALSE(edges[1].level);
    run_until(sched, after_sample(11, kGyroOdr));
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_TRUE(edges[2].level);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroFifo, Int2ShowsOverrunWhenFull) {
    TestSink sink;
    Scheduler sched;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    std::vector<Edge> edges;
    gyro.attach_drdy(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(gyro, l3gd20::CTRL_REG3, l3gd20::I2_ORUN.bit(), 0);
    gyro_fifo_on(gyro, l3gd20::kFmFifo, 0);
    run_until(sched, after_sample(40, kGyroOdr));
    ASSERT_EQ(edges.size(), 1u);
    EXPECT_TRUE(edges[0].level);
    EXPECT_NEAR(static_cast<double>(edges[0].t), 32e9 / kGyroOdr, 2.0) << "INT2 (I2_ORun) rises with the 32nd set";
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroFifo, TriggerModesAreReportedAndLeaveTheFifoInBypass) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_ramp, noiseless_gyro());
    gyro_fifo_on(gyro, l3gd20::kFmStreamToFifo, 0);
    ASSERT_EQ(sink.gaps.size(), 1u);
    EXPECT_NE(sink.gaps[0].find("0x2E = 0x60"), std::string::npos) << sink.gaps[0];
    EXPECT_EQ(read_reg(gyro, l3gd20::FIFO_SRC_REG, after_sample(5, kGyroOdr)), StFifo::EMPTY.bit());
}

namespace {
// Constant 100 dps on X: 11429 counts at 250 dps.
SensorTruth gyro_constant(Time) {
    SensorTruth s;
    s.rate_rad_s[0] = 100.0 / kRadToDeg;
    return s;
}
constexpr double kConstantCounts = 11429.0;
constexpr uint8_t kHpenOutSelHpf = l3gd20::HPEN.bit() | l3gd20::OUT_SEL.put(0, 1);  // CTRL_REG5: output through the HPF
}  // namespace

// Table 27 at 95 Hz, HPCF 0011: fc = 0.9 Hz, so tau = 1/(2 pi fc) = 0.177 s = 16.8 samples. A
// constant input at the filter's start decays as exp(-n / (tau ODR)); tolerance 1 count, the
// rounding of input and output.
TEST(GyroHighPass, NormalModeRemovesAConstantRateWithTheTableTimeConstant) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_constant, noiseless_gyro());
    write_reg(gyro, l3gd20::CTRL_REG2, gyro_high_pass(l3gd20::kHpNormal, 3), 0);
    write_reg(gyro, l3gd20::CTRL_REG5, kHpenOutSelHpf, 0);
    write_reg(gyro, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
    ASSERT_DOUBLE_EQ(gyro.hpf_cutoff_hz(), 0.9);
    const double tau_samples = kGyroOdr / (2.0 * M_PI * 0.9);
    for (int n : {1, 17, 34, 68, 170}) {
        const double want = kConstantCounts * std::exp(-n / tau_samples);
        const Set got = read_set(gyro, l3gd20::OUT_X_L, after_sample(n, kGyroOdr));
        EXPECT_NEAR(got.x, want, 1.0) << "sample " << n << " (" << n / tau_samples << " tau)";
    }
    EXPECT_LE(std::abs(read_set(gyro, l3gd20::OUT_X_L, after_sample(400, kGyroOdr)).x), 1)
        << "the constant rate is gone";
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroHighPass, FilterRunsOnEverySampleWhateverTheReadTiming) {
    TestSink sink;
    L3gd20 often(sink, gyro_constant, noiseless_gyro()), once(sink, gyro_constant, noiseless_gyro());
    for (L3gd20 *g : {&often, &once}) {
        write_reg(*g, l3gd20::CTRL_REG2, gyro_high_pass(l3gd20::kHpNormal, 3), 0);
        write_reg(*g, l3gd20::CTRL_REG5, kHpenOutSelHpf, 0);
        write_reg(*g, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
    }
    for (int n = 1; n < 30; ++n) read_set(often, l3gd20::OUT_X_L, after_sample(n, kGyroOdr));
    EXPECT_EQ(read_set(often, l3gd20::OUT_X_L, after_sample(30, kGyroOdr)).x,
              read_set(once, l3gd20::OUT_X_L, after_sample(30, kGyroOdr)).x);
}

TEST(GyroHighPass, ReferenceModeSubtractsReference) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_constant, noiseless_gyro());
    write_reg(gyro, l3gd20::CTRL_REG2, gyro_high_pass(l3gd20::kHpReference), 0);
    write_reg(gyro, l3gd20::REFERENCE, 0x10, 0);  // +16 steps of 256 LSB (the model's REFERENCE weight)
    write_reg(gyro, l3gd20::CTRL_REG5, kHpenOutSelHpf, 0);
    write_reg(gyro, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
    EXPECT_EQ(read_set(gyro, l3gd20::OUT_X_L, after_sample(1, kGyroOdr)).x,
              static_cast<int>(kConstantCounts) - 16 * 256);
    EXPECT_EQ(read_set(gyro, l3gd20::OUT_X_L, after_sample(20, kGyroOdr)).x,
              static_cast<int>(kConstantCounts) - 16 * 256)
        << "reference mode has no dynamics: output = input - REFERENCE";
    write_reg(gyro, l3gd20::REFERENCE, 0xF0, after_sample(20, kGyroOdr));  // -16: two's complement
    EXPECT_EQ(read_set(gyro, l3gd20::OUT_X_L, after_sample(21, kGyroOdr)).x,
              static_cast<int>(kConstantCounts) + 16 * 256);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(GyroHighPass, ReadingReferenceResetsTheFilterInHpm00) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_constant, noiseless_gyro());
    write_reg(gyro, l3gd20::CTRL_REG2, gyro_high_pass(l3gd20::kHpNormalResetOnRead, 9), 0);
    write_reg(gyro, l3gd20::CTRL_REG5, kHpenOutSelHpf, 0);
    write_reg(gyro, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
    EXPECT_GT(read_set(gyro, l3gd20::OUT_X_L, after_sample(5, kGyroOdr)).x, 11000)
        << "0.009 Hz barely decays in 5 samples";
    read_reg(gyro, l3gd20::REFERENCE, after_sample(5, kGyroOdr));
    EXPECT_EQ(read_set(gyro, l3gd20::OUT_X_L, after_sample(6, kGyroOdr)).x, 0) << "table 26: HPM 00 resets on reading";
}

TEST(GyroHighPass, AutoresetAndLpf2AreReportedAsUnmodelled) {
    TestSink sink;
    L3gd20 gyro(sink, gyro_constant, noiseless_gyro());
    write_reg(gyro, l3gd20::CTRL_REG2, gyro_high_pass(l3gd20::kHpAutoreset), 0);
    write_reg(gyro, l3gd20::CTRL_REG5, l3gd20::HPEN.bit() | l3gd20::OUT_SEL.put(0, 2), 0);  // Out_Sel 10: LPF2
    ASSERT_EQ(sink.gaps.size(), 2u);
    EXPECT_NE(sink.gaps[0].find("0x21 = 0x30"), std::string::npos) << sink.gaps[0];
    EXPECT_NE(sink.gaps[1].find("0x24 = 0x12"), std::string::npos) << sink.gaps[1];
}

TEST(AccelFifo, FifoModeFillsThirtyTwoSetsSetsOverrunAndStops) {
    TestSink sink;
    const Lsm303Params params = noiseless_accel();
    Lsm303Accel accel(sink, accel_ramp, params);
    accel_fifo_on(accel, lsm303::kFmFifo, 0);
    const Time t = after_sample(45, kAccelOdr);
    const uint8_t src = read_reg(accel, lsm303::FIFO_SRC_REG_A, t);
    EXPECT_TRUE(StFifo::OVRN.on(src));
    EXPECT_EQ(StFifo::FSS.get(src), 31u);
    for (int k = 0; k < 32; ++k)
        expect_set(read_set(accel, lsm303::OUT_X_L_A, t), accel_sample(k + 1), "FIFO mode keeps 1..32:", k);
    EXPECT_EQ(read_reg(accel, lsm303::FIFO_SRC_REG_A, after_sample(60, kAccelOdr)), StFifo::EMPTY.bit())
        << "stopped when full";
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(AccelFifo, StreamModeKeepsTheNewestThirtyTwoAndFssCounts) {
    TestSink sink;
    const Lsm303Params params = noiseless_accel();
    Lsm303Accel accel(sink, accel_ramp, params);
    accel_fifo_on(accel, lsm303::kFmStream, 0);
    EXPECT_EQ(StFifo::FSS.get(read_reg(accel, lsm303::FIFO_SRC_REG_A, after_sample(7, kAccelOdr))), 7u);
    const Time t = after_sample(50, kAccelOdr);
    EXPECT_TRUE(StFifo::OVRN.on(read_reg(accel, lsm303::FIFO_SRC_REG_A, t)));
    for (int k = 0; k < 32; ++k)
        expect_set(read_set(accel, lsm303::OUT_X_L_A, t), accel_sample(19 + k), "stream keeps 19..50:", k);
    EXPECT_TRUE(StFifo::EMPTY.on(read_reg(accel, lsm303::FIFO_SRC_REG_A, t)));
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(AccelFifo, Int1WatermarkAboveFthAndOverrun) {
    TestSink sink;
    Scheduler sched;
    const Lsm303Params params = noiseless_accel();
    Lsm303Accel accel(sink, accel_ramp, params);
    std::vector<Edge> edges;
    accel.attach_int1(sched, [&](Time t, bool l) { edges.push_back({t, l}); });
    write_reg(accel, lsm303::CTRL_REG3_A, lsm303::I1_WTM.bit(), 0);
    accel_fifo_on(accel, lsm303::kFmFifo, 10);
    run_until(sched, after_sample(10, kAccelOdr));
    EXPECT_TRUE(edges.empty()) << "10 sets do not exceed FTH 10";
    run_until(sched, after_sample(11, kAccelOdr));
    ASSERT_EQ(edges.size(), 1u) << "INT1 (I1_WTM) rises when the content exceeds FTH";
    EXPECT_TRUE(edges[0].level);
    EXPECT_NEAR(static_cast<double>(edges[0].t), static_cast<double>(at_sample(11, kAccelOdr)), 2.0);
    // Overrun instead: the pin follows the full FIFO.
    write_reg(accel, lsm303::CTRL_REG3_A, lsm303::I1_OVERRUN.bit(), after_sample(11, kAccelOdr));
    ASSERT_EQ(edges.size(), 2u);
    EXPECT_FALSE(edges[1].level);
    run_until(sched, after_sample(40, kAccelOdr));
    ASSERT_EQ(edges.size(), 3u);
    EXPECT_NEAR(static_cast<double>(edges[2].t), static_cast<double>(at_sample(32, kAccelOdr)), 2.0)
        << "with the 32nd set";
    read_set(accel, lsm303::OUT_X_L_A, after_sample(40, kAccelOdr));
    ASSERT_EQ(edges.size(), 4u) << "reading a set leaves the FIFO no longer full";
    EXPECT_FALSE(edges[3].level);
    EXPECT_TRUE(sink.errors.empty()) << sink.errors.front();
}

TEST(AccelFifo, TriggerModeIsReported) {
    TestSink sink;
    const Lsm303Params params = noiseless_accel();
    Lsm303Accel accel(sink, accel_ramp, params);
    accel_fifo_on(accel, lsm303::kFmTrigger, 0);
    ASSERT_EQ(sink.gaps.size(), 1u);
    EXPECT_NE(sink.gaps[0].find("0x2E = 0xC0"), std::string::npos) << sink.gaps[0];
    EXPECT_EQ(read_reg(accel, lsm303::FIFO_SRC_REG_A, after_sample(5, kAccelOdr)), StFifo::EMPTY.bit());
}

// Cross-axis sensitivity (AxisErrorModel::cross_axis): an axis also reads a fraction of the others.
TEST(SensorErrors, CrossAxisLeaksTheOtherAxesInputIntoEachAxis) {
    TestSink sink;
    const auto x_only = [](Time) {
        SensorTruth s;
        s.rate_rad_s[0] = 10000.0 * kGyroDpsPerDigit / kRadToDeg;  // 10000 counts on X, nothing on Y and Z
        return s;
    };
    L3gd20Params params = noiseless_gyro();
    params.axis[1].cross_axis = 0.02;
    L3gd20 gyro(sink, x_only, params);
    write_reg(gyro, l3gd20::CTRL_REG1, kGyroOn95Hz, 0);
    const Set got = read_set(gyro, l3gd20::OUT_X_L, after_sample(3, kGyroOdr));
    EXPECT_EQ(got.x, 10000);
    EXPECT_EQ(got.y, 200) << "2 % of X reaches Y";
    EXPECT_EQ(got.z, 0) << "Z has no cross-axis term";
}
