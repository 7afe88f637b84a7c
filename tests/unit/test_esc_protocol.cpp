// SPDX-License-Identifier: MIT
// ESC protocol decoders (harness/src/runtime/esc_protocol.hpp) on timed waveform changes
// built here as a logic analyser would see a pin, and on the chip: TIM3 driving DShot from a
// DMA burst into CCR1..CCR4 (RM0091 17.3.19 / 18.3.17 DMA burst mode, 18.4.19-18.4.20).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include "board_file.hpp"
#include "board_header.hpp"
#include "chip_host.hpp"
#include "hil/stm32f072.hpp"
#include "input_error.hpp"
#include "runtime/esc_protocol.hpp"
#include "temp_file.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {

constexpr double kUs = 1e-6;

// The waves a timer channel reports for a bit string ('1'/'0' per bit, most significant
// first) at bit time bit_s with the given duties, followed by the line low: a change only
// where the period or the high time changes, as Stm32f0Tim::on_wave does.
struct Change {
    Time t;
    PwmWave w;
};
std::vector<Change> waves_of(const std::string &bits, double bit_s, Time start, double one = 0.75, double zero = 0.375) {
    std::vector<Change> out;
    Time t = start;
    for (size_t i = 0; i < bits.size(); ++i) {
        const PwmWave w{bit_s, (bits[i] == '1' ? one : zero) * bit_s};
        if (out.empty() || out.back().w != w) out.push_back({t, w});
        t += static_cast<Time>(bit_s * 1e9 + 0.5);
    }
    out.push_back({t, PwmWave{bit_s, 0}});  // the gap: CCR = 0, the line low
    return out;
}
std::string binary(uint16_t frame) {
    std::string s;
    for (int b = 15; b >= 0; --b) s += ((frame >> b) & 1u) ? '1' : '0';
    return s;
}
std::vector<DshotFrame> decode(DshotDecoder &d, const std::vector<Change> &changes) {
    std::vector<DshotFrame> frames;
    for (const auto &c : changes)
        if (auto f = d.on_wave(c.t, c.w)) frames.push_back(*f);
    return frames;
}

}  // namespace

// The frame layout worked by hand from the DShot description (11-bit value, telemetry bit,
// CRC = XOR of the three nibbles of the 12 bits), on the example value 1046 used in the
// community write-up "DSHOT - the missing handbook" (brushlesswhoop.com):
// 1046 = 100 0001 0110b; with telemetry 0 the 12 bits are 1000 0010 1100b = 0x82C;
// CRC = 0x8 ^ 0x2 ^ 0xC = 0x6; the frame is 0x82C6. With telemetry 1: 0x82D, 8 ^ 2 ^ D = 7,
// 0x82D7. Zero throttle (48): 0x060, 0 ^ 6 ^ 0 = 6: 0x0606. Disarmed (0): 0x0000.
TEST(DshotFrame, WorkedExamples) {
    EXPECT_EQ(dshot_frame(1046, false), 0x82C6);
    EXPECT_EQ(dshot_frame(1046, true), 0x82D7);
    EXPECT_EQ(dshot_frame(48, false), 0x0606);
    EXPECT_EQ(dshot_frame(0, false), 0x0000);
    EXPECT_EQ(dshot_frame(2047, false), 0xFFEE);  // 0xFFE: F ^ F ^ E = E
}

TEST(DshotDecoder, DecodesThrottleAndTelemetryFromRunsOfEqualBits) {
    const double bit = 1.0 / 300e3;
    DshotDecoder d(EscProtocol::dshot300, 0.025);
    // 0x82C6 has runs of up to five equal bits: one wave lasting five periods each.
    const auto changes = waves_of("1000001011000110", bit, 1'000'000);
    EXPECT_LT(changes.size(), 17u) << "equal bits are one wave";
    auto frames = decode(d, changes);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_TRUE(frames[0].ok) << frames[0].error;
    EXPECT_EQ(frames[0].bits, 0x82C6);
    EXPECT_EQ(frames[0].value, 1046u);
    EXPECT_FALSE(frames[0].telemetry);
    EXPECT_NEAR(d.command().throttle, (1046.0 - 48.0) / 1999.0, 1e-12);
    EXPECT_TRUE(d.command().signal);
    frames = decode(d, waves_of(binary(0x82D7), bit, 2'000'000));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_TRUE(frames[0].ok && frames[0].telemetry && frames[0].value == 1046u) << frames[0].error;
}

TEST(DshotDecoder, DisarmedAndCommandsAreZeroThrottleWithSignal) {
    const double bit = 1.0 / 600e3;
    DshotDecoder d(EscProtocol::dshot600, 0.025);
    // All zeros: one wave of sixteen 37.5 % periods.
    auto frames = decode(d, waves_of(binary(dshot_frame(0, false)), bit, 1000));
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_TRUE(frames[0].ok) << frames[0].error;
    EXPECT_EQ(frames[0].value, 0u);
    EXPECT_TRUE(d.command().signal);
    EXPECT_EQ(d.command().throttle, 0.0);
    frames = decode(d, waves_of(binary(dshot_frame(10, true)), bit, 100'000));  // command 10 (save settings)
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_TRUE(frames[0].ok && frames[0].command());
    EXPECT_EQ(d.command().throttle, 0.0);
}

TEST(DshotDecoder, BadCrcWrongBitCountAndBitTimeAreErrorsAndTheLastGoodCommandHolds) {
    const double bit = 1.0 / 150e3;
    DshotDecoder d(EscProtocol::dshot150, 0.025);
    ASSERT_TRUE(decode(d, waves_of(binary(0x82C6), bit, 0))[0].ok);
    auto f = decode(d, waves_of(binary(0x82C7), bit, 1'000'000));  // CRC off by one
    ASSERT_EQ(f.size(), 1u);
    EXPECT_FALSE(f[0].ok);
    EXPECT_NE(f[0].error.find("CRC 0x7, expected 0x6"), std::string::npos) << f[0].error;
    f = decode(d, waves_of(binary(0x82C6).substr(1), bit, 2'000'000));  // 15 bits
    ASSERT_EQ(f.size(), 1u);
    EXPECT_NE(f[0].error.find("15 bits"), std::string::npos) << f[0].error;
    f = decode(d, waves_of(binary(0x82C6) + "1", bit, 3'000'000));  // 17 bits
    EXPECT_NE(f[0].error.find("17"), std::string::npos) << f[0].error;
    EXPECT_EQ(d.errors(), 3u);
    EXPECT_EQ(d.frames(), 1u);
    EXPECT_TRUE(d.command().signal) << "a bad frame leaves the last good command";
    EXPECT_NEAR(d.command().throttle, 998.0 / 1999.0, 1e-12);
}

// The tolerances: a bit time within 10 % of the protocol's, a duty within 12.5 points of
// 37.5 % or 75 %.
TEST(DshotDecoder, BitTimingTolerances) {
    const double bit = 1.0 / 300e3;
    const auto one_frame = [&](double bit_s, double one, double zero) {
        DshotDecoder d(EscProtocol::dshot300, 0.025);
        auto f = decode(d, waves_of(binary(0x82C6), bit_s, 0, one, zero));
        return f.size() == 1 ? f[0] : DshotFrame{};
    };
    EXPECT_TRUE(one_frame(bit * 1.09, 0.75, 0.375).ok);
    EXPECT_TRUE(one_frame(bit * 0.91, 0.75, 0.375).ok);
    const DshotFrame slow = one_frame(bit * 1.11, 0.75, 0.375);
    EXPECT_FALSE(slow.ok);
    EXPECT_NE(slow.error.find("bit time 3.700 us"), std::string::npos) << slow.error;
    EXPECT_FALSE(one_frame(bit * 0.89, 0.75, 0.375).ok);
    EXPECT_TRUE(one_frame(bit, 0.86, 0.26).ok);
    const DshotFrame half = one_frame(bit, 0.75, 0.55);  // a 0 at 55 %: neither
    EXPECT_FALSE(half.ok);
    EXPECT_NE(half.error.find("neither a 0"), std::string::npos) << half.error;
    // DShot300 bits read by a DShot600 ESC: twice its bit time.
    DshotDecoder fast(EscProtocol::dshot600, 0.025);
    EXPECT_FALSE(decode(fast, waves_of(binary(0x82C6), bit, 0))[0].ok);
}

TEST(DshotDecoder, AWaveChangedMidBitIsAnError) {
    const double bit = 1.0 / 300e3;
    DshotDecoder d(EscProtocol::dshot300, 0.025);
    std::vector<Change> c = waves_of(binary(0x82C6), bit, 0);
    c[1].t += static_cast<Time>(bit * 0.5e9);  // the first run of bits half a bit longer
    const auto f = decode(d, c);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_FALSE(f[0].ok);
    EXPECT_NE(f[0].error.find("not a whole number"), std::string::npos) << f[0].error;
}

// The ESC holds the last good command for hold_s, then has no signal.
TEST(DshotDecoder, HoldsThenTimesOut) {
    const double bit = 1.0 / 300e3;
    DshotDecoder d(EscProtocol::dshot300, 0.025);
    const auto f = decode(d, waves_of(binary(0x82C6), bit, 0));
    ASSERT_TRUE(f[0].ok);
    EXPECT_EQ(d.hold_until(), f[0].t + 25'000'000);
    d.expire(f[0].t + 25'000'000);
    EXPECT_TRUE(d.command().signal);
    d.expire(f[0].t + 25'000'001);
    EXPECT_FALSE(d.command().signal);
    EXPECT_EQ(d.hold_until(), kNever);
}

// The analogue protocols: the middle of each range is half throttle; a train slower than the
// ESC's signal-loss time, a stopped timer or a pin held high are no signal.
TEST(AnalogEscDecoder, RangesOfEachProtocol) {
    const struct {
        EscProtocol p;
        double mid_us, period_us;
    } cases[] = {{EscProtocol::pwm, 1500, 2500}, {EscProtocol::oneshot125, 187.5, 500}, {EscProtocol::oneshot42, 63, 200},
                 {EscProtocol::multishot, 15, 40}};
    for (const auto &c : cases) {
        AnalogEscDecoder d(c.p, 0.025);
        const EscCommand m = d.on_wave({c.period_us * kUs, c.mid_us * kUs});
        EXPECT_TRUE(m.signal) << esc_protocol_spec(c.p).name;
        EXPECT_NEAR(m.throttle, 0.5, 1e-9) << esc_protocol_spec(c.p).name;
        EXPECT_EQ(d.on_wave({c.period_us * kUs, esc_protocol_spec(c.p).max_pulse_s * 1.1}).throttle, 1.0);
        EXPECT_FALSE(d.on_wave({0.030, c.mid_us * kUs}).signal) << "slower than the 25 ms signal loss";
        EXPECT_FALSE(d.on_wave({}).signal);
        EXPECT_FALSE(d.on_wave({c.period_us * kUs, c.period_us * kUs}).signal) << "high all the period: no pulse";
    }
}

TEST(EscProtocols, NamesAndTimings) {
    ASSERT_NE(find_esc_protocol("dshot300"), nullptr);
    EXPECT_NEAR(find_esc_protocol("dshot150")->bit_s(), 6.667e-6, 1e-9);
    EXPECT_NEAR(find_esc_protocol("dshot300")->bit_s(), 3.333e-6, 1e-9);
    EXPECT_NEAR(find_esc_protocol("dshot600")->bit_s(), 1.667e-6, 1e-9);
    EXPECT_EQ(find_esc_protocol("dshot1200"), nullptr);
    EXPECT_EQ(esc_protocol_names(), "pwm, oneshot125, oneshot42, multishot, dshot150, dshot300, dshot600");
}

// On the chip, from the HSI's 8 MHz (TIM3 PSC 0, ARR 26: a 3.375 us bit, 1.25 % slower than
// DShot300's; a 1 is CCR 20 of 27 ticks, 74 %; a 0 is CCR 10, 37 %): TIM3's update DMA
// request on channel 3 (RM0091 table 30) with DCR DBA = CCR1, DBL = 3 bursts four
// half-words into CCR1..CCR4 per update (17.3.19: "on a given timer event, the timer
// launches a sequence of DMA requests"), the CCRs preloaded (OCxPE) so each takes effect at
// the next update: 16 bits of a frame per channel, then two slots of 0 (the gap).
TEST(DshotOnChip, Tim3DmaBurstDrivesFourChannels) {
    TestSink sink;
    Scheduler sched;
    I2cBus bus;
    constexpr uint32_t kRam = 0x20000000u;
    constexpr unsigned kSlots = 18;
    uint16_t ram[kSlots * 4] = {};
    const uint16_t frames[4] = {dshot_frame(1046, false), dshot_frame(1046, true), static_cast<uint16_t>(dshot_frame(300, false) ^ 1u),
                                dshot_frame(0, false)};
    for (unsigned s = 0; s < 16; ++s)
        for (unsigned ch = 0; ch < 4; ++ch) ram[s * 4 + ch] = ((frames[ch] >> (15 - s)) & 1u) ? 20 : 10;
    Stm32f072::Host host = test_host();
    host.mem_read = [&](uint32_t a, void *buf, unsigned n) {
        if (a < kRam || a + n > kRam + sizeof ram) return false;
        std::memcpy(buf, reinterpret_cast<const uint8_t *>(ram) + (a - kRam), n);
        return true;
    };
    Stm32f072 chip{sink, sched, bus, host};
    std::vector<DshotDecoder> dec(4, DshotDecoder(EscProtocol::dshot300, 0.025));
    std::vector<DshotFrame> got[4];
    chip.tim3.on_wave = [&](Time t, unsigned ch, PwmWave w) {
        if (auto f = dec[ch].on_wave(t, w)) got[ch].push_back(*f);
    };
    Time now = 0;
    const auto wr = [&](uint32_t a, uint32_t v) { chip.write(a, 4, v, now); };
    constexpr uint32_t kTim3 = 0x40000400u, kDmaCh3 = 0x40020000u + 0x08u + 2u * 0x14u;
    wr(0x40021014u, 1u << 0);  // AHBENR DMAEN
    wr(0x4002101Cu, 1u << 1);  // APB1ENR TIM3EN
    wr(kTim3 + 0x28, 0);       // PSC
    wr(kTim3 + 0x2C, 26);      // ARR: 27 ticks a bit
    wr(kTim3 + 0x18, 0x6868);  // CCMR1: OC1M = OC2M = PWM mode 1, OC1PE, OC2PE
    wr(kTim3 + 0x1C, 0x6868);  // CCMR2: CH3, CH4 likewise
    wr(kTim3 + 0x20, 0x1111);  // CCER: CC1E..CC4E
    wr(kTim3 + 0x48, (3u << 8) | 13u);  // DCR: DBL = 3 (4 transfers), DBA = 13 (CCR1 at 0x34)
    wr(kTim3 + 0x14, 1);       // EGR UG
    wr(kTim3 + 0x0C, 1u << 8); // DIER UDE
    wr(kDmaCh3 + 0x04, kSlots * 4);        // CNDTR
    wr(kDmaCh3 + 0x08, kTim3 + 0x4C);      // CPAR: TIM3_DMAR
    wr(kDmaCh3 + 0x0C, kRam);              // CMAR
    wr(kDmaCh3 + 0x00, (1u << 10) | (1u << 8) | (1u << 7) | (1u << 4) | 1u);  // MSIZE, PSIZE 16 bits, MINC, DIR, EN
    wr(kTim3 + 0x00, 0x81);    // CR1: ARPE, CEN
    // As the session does: the DMA serves the requests after every event.
    for (Time n = sched.next(); n <= 200'000; n = sched.next()) {
        sched.run_due(now = n);
        chip.service_dma(now);
    }
    for (unsigned ch = 0; ch < 4; ++ch) ASSERT_EQ(got[ch].size(), 1u) << "channel " << ch + 1;
    EXPECT_TRUE(got[0][0].ok) << got[0][0].error;
    EXPECT_EQ(got[0][0].bits, 0x82C6);
    EXPECT_TRUE(got[1][0].ok && got[1][0].telemetry) << got[1][0].error;
    EXPECT_FALSE(got[2][0].ok);
    EXPECT_NE(got[2][0].error.find("CRC"), std::string::npos) << got[2][0].error;
    EXPECT_TRUE(got[3][0].ok && got[3][0].value == 0u) << got[3][0].error;
    // The first update (27 ticks of 125 ns after CEN) requests slot 0, the second loads it,
    // and the frame ends 16 bits later, on every channel at once: 18 x 3.375 us.
    EXPECT_EQ(got[0][0].t, 18 * 3375);
    EXPECT_EQ(got[3][0].t, got[0][0].t);
    EXPECT_TRUE(sink.errors.empty());
    EXPECT_TRUE(sink.gaps.empty());
}

// ---- the board key ----

namespace {
const std::string kBoards = std::string(HIL_SOURCE_DIR) + "/boards";
std::string board_with(const std::string &esc_lines) {
    return "name: esc-test\nmcu: stm32f072rb\n" + esc_lines +
           "buses:\n  i2c1: {scl: PB6, sda: PB7}\n"
           "sensors:\n  gyro: {chip: l3gd20, bus: i2c1, address: 0x6B}\n  accel: {chip: lsm303dlhc-accel, bus: i2c1, address: 0x19}\n"
           "  mag: {chip: lsm303dlhc-mag, bus: i2c1, address: 0x1E}\nlink: {usart: usart1, tx: PA9, rx: PA10}\n";
}
const char *kFourEscs = "escs:\n  - {motor: 1, timer: tim3, channel: 1, pin: PA6}\n  - {motor: 2, timer: tim3, channel: 2, pin: PA7}\n"
                        "  - {motor: 3, timer: tim3, channel: 3, pin: PB0}\n  - {motor: 4, timer: tim3, channel: 4, pin: PB1}\n";
Board load_text(const std::string &text) {
    static int n = 0;
    return load_board(write_temp("esc_board_" + std::to_string(getpid()) + "_" + std::to_string(++n) + ".yaml", text), kBoards);
}
}  // namespace

TEST(EscBoardKey, ProtocolsFromTheBoardAndPerEsc) {
    const Board d = load_board(kBoards + "/paper-rig-dshot.yaml", kBoards);
    for (const auto &e : d.escs) EXPECT_EQ(e.protocol, "dshot300");
    EXPECT_NE(board_header(d).find("constexpr uint8_t kEscProtocol = kEscDshot;  // dshot300"), std::string::npos);
    EXPECT_NE(board_header(d).find("kEscDshotBitHz = 300000;"), std::string::npos);
    EXPECT_NE(board_header(load_board(kBoards + "/paper-rig.yaml", kBoards)).find("kEscProtocol = kEscPwm;"), std::string::npos);
    const Board mixed = load_text(board_with(std::string("esc_protocol: oneshot125\n") +
                                             "escs:\n  - {motor: 1, timer: tim3, channel: 1, pin: PA6, protocol: dshot600}\n"
                                             "  - {motor: 2, timer: tim2, channel: 2, pin: PA1}\n"));
    ASSERT_EQ(mixed.escs.size(), 2u);
    EXPECT_EQ(mixed.escs[0].protocol, "dshot600");
    EXPECT_EQ(mixed.escs[1].protocol, "oneshot125");
}

TEST(EscBoardKey, UnknownProtocolsAndWhatTheFlightFirmwareCannotDriveAreErrors) {
    const std::string e1 = error_of([&] { load_text(board_with(std::string("esc_protocol: dshot1200\n") + kFourEscs)); });
    EXPECT_NE(e1.find(":3: 'esc_protocol': unknown ESC protocol 'dshot1200' (pwm, oneshot125"), std::string::npos) << e1;
    const std::string e2 = error_of([&] {
        load_text(board_with("escs:\n  - {motor: 1, timer: tim3, channel: 1, pin: PA6, protocol: Dshot300}\n"));
    });
    EXPECT_NE(e2.find(":4: 'protocol': unknown ESC protocol 'Dshot300'"), std::string::npos) << e2;
    const std::string e3 = error_of([&] { board_header(load_text(board_with(std::string("esc_protocol: multishot\n") + kFourEscs))); });
    EXPECT_NE(e3.find("with pwm, dshot150, dshot300 or dshot600, not multishot"), std::string::npos) << e3;
    std::string split = kFourEscs;
    split.replace(split.find("pin: PB1}"), 9, "pin: PB1, protocol: pwm}");
    const std::string e4 = error_of([&] { board_header(load_text(board_with(std::string("esc_protocol: dshot300\n") + split))); });
    EXPECT_NE(e4.find("its four ESCs read one protocol (dshot300 and pwm given)"), std::string::npos) << e4;
}
