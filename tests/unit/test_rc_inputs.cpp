// SPDX-License-Identifier: MIT
// RC receivers as case inputs (harness/src/rc_frames.cpp, rc_inputs.cpp, case_inputs.cpp):
// the frames against numbers from outside the code (the CRC-8/DVB-S2 catalogue's check value,
// SBUS channel bits placed by hand, the 988/1500/2012 us ends of the 11-bit range), the case
// keys and every error with file:line, and the timing at the chip's pins and USART: each PPM
// and PWM edge at the ns the case asks for, each SBUS byte in RDR (8E2, inverted line) at the
// end of its stop bits, 120 us a byte at 100 kbaud.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "case_file.hpp"
#include "chip_host.hpp"
#include "hil/rc_frames.hpp"
#include "hil/stm32f0_usart.hpp"
#include "input_error.hpp"
#include "rc_inputs.hpp"
#include "runtime/input_driver.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
const char *kPath = "/tmp/hil_unit_rc.yaml";
Case parse(const std::string &lines, double duration_s = 1) {
    return parse_case("name: rc\nduration_s: " + std::to_string(duration_s) + "\n" + lines, kPath, rigs());
}
std::string error(const std::string &lines) { return error_of([&] { parse(lines); }); }
bool has(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }
constexpr uint32_t kGpioa = 0x48000000u, kRccAhbEnr = 0x40021014u, kRccApb1Enr = 0x4002101Cu;
}  // namespace

TEST(RcFrames, Crc8IsTheDvbS2CataloguesCheckValue) {
    // CRC-8/DVB-S2 (poly 0xD5, init 0, no reflection, no xorout): check = 0xBC (Greg Cook's CRC catalogue).
    const char *check = "123456789";
    EXPECT_EQ(rc::crc8_d5(reinterpret_cast<const uint8_t *>(check), std::strlen(check)), 0xBC);
}

TEST(RcFrames, SbusChannelsArePacked11BitsLsbFirst) {
    rc::Channels ch{};
    ch[0] = 0x7FF;  // channel 1: bits 0-10
    ch[1] = 0x7FF;  // channel 2: bits 11-21
    ch[15] = 0x003; // channel 16: bits 165-175, its bits 0 and 1 byte 20's bits 5 and 6
    const auto f = rc::sbus_frame(ch, rc::kSbusFailsafe);
    EXPECT_EQ(f[0], 0x0F);
    EXPECT_EQ(f[1], 0xFF);
    EXPECT_EQ(f[2], 0xFF);  // channel 1's bits 8-10 (0x07), channel 2's bits 0-4 (0xF8)
    EXPECT_EQ(f[3], 0x3F);  // channel 2's bits 5-10
    EXPECT_EQ(f[21], 0x60);
    EXPECT_EQ(f[22], 0x00);
    EXPECT_EQ(f[23], 0x08);
    EXPECT_EQ(f[24], 0x00);
    EXPECT_EQ(rc::unpack_channels(&f[1]), ch);
}

TEST(RcFrames, ValuesMapToMicrosecondsAsBetaflightAndTbsDo) {
    EXPECT_DOUBLE_EQ(rc::us_from_value(172), 987.5);
    EXPECT_DOUBLE_EQ(rc::us_from_value(992), 1500.0);
    EXPECT_DOUBLE_EQ(rc::us_from_value(1811), 2011.875);
    EXPECT_EQ(rc::value_from_us(1000), 192);
    EXPECT_EQ(rc::value_from_us(2000), 1792);
    EXPECT_EQ(rc::value_from_us(5000), 2047);
}

TEST(RcFrames, CrsfFrameHasAddressLengthTypeAndCrc) {
    rc::Channels ch;
    ch.fill(992);
    const auto f = rc::crsf_rc_frame(ch);
    EXPECT_EQ(f[0], 0xC8);
    EXPECT_EQ(f[1], 24);
    EXPECT_EQ(f[2], 0x16);
    EXPECT_EQ(rc::unpack_channels(&f[3]), ch);
    EXPECT_EQ(f[25], rc::crc8_d5(&f[2], 23));
    // A receiver's check: the CRC over type, payload and CRC is 0 (the remainder of a whole codeword).
    EXPECT_EQ(rc::crc8_d5(&f[2], 24), 0);
}

TEST(RcInputs, SbusFramesCarryTheReferenceOnItsChannel) {
    const Case c = parse(
        "board: paper-rig-rc-sbus\nreference:\n  - {type: step, at_s: 0.5, value_rad: 1.0}\n"
        "inputs:\n  - {at_s: 0.005, rc: sbus, usart: usart2, channels: {1: 1000, 2: {reference: {range_rad: [-1, 1]}}}}\n");
    ASSERT_EQ(c.inputs.ports.size(), 1u);
    const SerialPort &p = c.inputs.ports[0];
    EXPECT_EQ(p.usart, 2u);
    EXPECT_EQ(p.rx.name(), "PA3");
    EXPECT_EQ(p.baud, 100000);
    EXPECT_EQ(p.parity, 1u);
    EXPECT_EQ(p.stop_bits, 2);
    EXPECT_TRUE(p.inverted);
    ASSERT_EQ(c.inputs.sends.size(), 143u);  // 0.005 + k x 0.007 < 1 s: k = 0 .. 142
    EXPECT_EQ(c.inputs.sends[0].at_ns, 5'000'000);
    EXPECT_EQ(c.inputs.sends[71].at_ns, 502'000'000);
    EXPECT_EQ(c.inputs.sends[0].what, "rc sbus every 7 ms until 1 s into usart2 RX (PA3)");
    EXPECT_TRUE(c.inputs.sends[1].what.empty());
    const auto before = rc::unpack_channels(&c.inputs.sends[70].bytes[1]), after = rc::unpack_channels(&c.inputs.sends[71].bytes[1]);
    EXPECT_EQ(before[0], 192);   // 1000 us
    EXPECT_EQ(before[1], 992);   // 0 rad: 1500 us
    EXPECT_EQ(after[1], 1792);   // 1 rad: 2000 us
    EXPECT_EQ(after[2], 992);    // a channel not given: 1500 us
}

TEST(RcInputs, SbusFailsafeFlagsOnlyInTheirWindow) {
    const Case c = parse("board: paper-rig-rc-sbus\ninputs:\n  - {at_s: 0, rc: sbus, usart: usart2, frame_interval_ms: 10, failsafe_s: [0.5, 0.6]}\n");
    ASSERT_EQ(c.inputs.sends.size(), 100u);
    EXPECT_EQ(c.inputs.sends[49].bytes[23], 0x00);
    EXPECT_EQ(c.inputs.sends[50].bytes[23], rc::kSbusFailsafe | rc::kSbusFrameLost);
    EXPECT_EQ(c.inputs.sends[59].bytes[23], rc::kSbusFailsafe | rc::kSbusFrameLost);
    EXPECT_EQ(c.inputs.sends[60].bytes[23], 0x00);
    EXPECT_TRUE(has(error("link: false\ninputs:\n  - {at_s: 0, rc: ppm, pin: PA0, failsafe_s: [0.1, 0.2]}\n"), ":5: 'failsafe_s' is SBUS's"));
}

TEST(RcInputs, PpmAndPwmEdgesAreTheChannelsWidths) {
    const Case c = parse(
        "link: false\ninputs:\n  - {at_s: 0.01, rc: ppm, pin: PA0, channels: {1: 1000, 2: {points: [[0, 1100], [0.5, 1100], [0.5, 1900]]}}}\n"
        "  - {at_s: 0, rc: pwm, pins: [PA1, PA2], frame_interval_ms: 20, channels: {2: 2000}}\n");
    ASSERT_EQ(c.inputs.pins.size(), 3u);
    const PinInput &ppm = c.inputs.pins[0];
    ASSERT_EQ(ppm.kind, PinInput::Kind::train);
    ASSERT_EQ(ppm.edges_ns.size(), 44u * 18u);  // 0.01 + k x 0.0225 < 1 s: 44 frames of 9 marks
    EXPECT_EQ(ppm.edges_ns[0], 10'000'000);
    EXPECT_EQ(ppm.edges_ns[1], 10'400'000);       // the 400 us mark
    EXPECT_EQ(ppm.edges_ns[2] - ppm.edges_ns[0], 1'000'000);  // channel 1
    EXPECT_EQ(ppm.edges_ns[4] - ppm.edges_ns[2], 1'100'000);  // channel 2 before its step
    const size_t late = 23 * 18;                                // frame 23 starts at 0.5275 s
    EXPECT_EQ(ppm.edges_ns[late + 4] - ppm.edges_ns[late + 2], 1'900'000);
    EXPECT_EQ(ppm.edges_ns[late + 6] - ppm.edges_ns[late + 4], 1'500'000);  // channel 3: 1500 us
    const PinInput &pwm2 = c.inputs.pins[2];
    EXPECT_EQ(pwm2.pin.name(), "PA2");
    EXPECT_EQ(pwm2.edges_ns.size(), 100u);
    EXPECT_EQ(pwm2.edges_ns[3] - pwm2.edges_ns[2], 2'000'000);
    EXPECT_EQ(pwm2.edges_ns[2], 20'000'000);
    EXPECT_EQ(c.inputs.pins[1].edges_ns[1], 1'500'000);
}

TEST(RcInputs, EveryErrorNamesFileAndLine) {
    const std::string in = "inputs:\n  - ";
    EXPECT_TRUE(has(error(in + "{at_s: 0, rc: dsm2, usart: usart2}\n"), ":4: 'rc' is sbus, crsf, ppm or pwm"));
    EXPECT_TRUE(has(error(in + "{at_s: 0, rc: sbus, usart: usart1}\n"), ":4: usart1 is the board's link"));
    EXPECT_TRUE(has(error(in + "{at_s: 0, rc: sbus, pin: PA0}\n"), ":4: rc sbus takes 'usart', not 'pin'"));
    EXPECT_TRUE(has(error(in + "{at_s: 0, rc: sbus, usart: usart2}\n"), ":4: board paper-rig wires no RX pin to usart2"));
    EXPECT_TRUE(has(error("board: paper-rig-rc-sbus\n" + in + "{at_s: 0, rc: sbus, usart: usart2, channels: {17: 1500}}\n"),
                    ":5: 'channels' = 17 is out of range"));
    EXPECT_TRUE(has(error("board: paper-rig-rc-sbus\n" + in + "{at_s: 0, rc: sbus, usart: usart2, channels: {1: 3000}}\n"),
                    ":5: 'channel value (us)' = 3000 is out of range"));
    EXPECT_TRUE(has(error("board: paper-rig-rc-sbus\nreference:\n  - {type: step, at_s: 0.5, value_rad: 1.0}\n" + in +
                          "{at_s: 0, rc: sbus, usart: usart2, channels: {2: {reference: {range_rad: [-0.5, 0.5]}}}}\n"),
                    ":7: the case's reference reaches 1 rad, outside range_rad [-0.5, 0.5]"));
    EXPECT_TRUE(has(error("link: false\n" + in + "{at_s: 0, rc: ppm, pin: PA0, frame_interval_ms: 10}\n"), ":5: rc ppm needs at least"));
    EXPECT_TRUE(has(error("link: false\n" + in + "{at_s: 0, rc: ppm, pin: PA6}\n"), ":5: pin: PA6 is motor 1's ESC output"));
    EXPECT_TRUE(has(error("board: paper-rig-rc-sbus\n" + in + "{at_s: 0, rc: sbus, usart: usart2}\n  - {at_s: 0.5, usart: usart2, text: hi}\n"),
                    ":6: usart2 carries the rc input at line 5"));
    EXPECT_TRUE(has(error("board: paper-rig-rc-sbus\nlink: false\n" + in + "{at_s: 0, pin: PA3, level: low}\n"),
                    ":6: pin: PA3 is the RC receiver's line (rc_input)"));
}

TEST(RcInputs, TravelInRunJson) {
    Case c = parse("board: paper-rig-rc-sbus\nlink: false\ninputs:\n  - {at_s: 0, rc: sbus, usart: usart2}\n  - {at_s: 0, rc: ppm, pin: PA0}\n");
    RunConfig rc;
    rc.inputs = c.inputs;
    const RunConfig back = run_config_from_json(to_json(rc));
    ASSERT_EQ(back.inputs.ports.size(), 1u);
    EXPECT_TRUE(back.inputs.ports[0].inverted);
    EXPECT_EQ(back.inputs.ports[0].stop_bits, 2);
    EXPECT_EQ(back.inputs.ports[0].parity, 1u);
    EXPECT_EQ(back.inputs.pins[0].edges_ns, c.inputs.pins[0].edges_ns);
    EXPECT_EQ(back.inputs.sends.size(), c.inputs.sends.size());
}

// The timing error at the pin against the case's request, on the chip models: PPM's edges in
// GPIOA's IDR at their ns, and each SBUS byte in USART2's RDR at its frame's start plus
// (i + 1) x 12 bit times (8E2), with the parity bit as RDR's bit 8 and no PE/FE.
TEST(RcInputs, EdgesAndBytesArriveWhenTheCaseAsks) {
    Case c = parse("board: paper-rig-rc-sbus\ninputs:\n  - {at_s: 0.002, rc: sbus, usart: usart2, channels: {1: 2000}}\n"
                   "  - {at_s: 0.006, rc: ppm, pin: PA0, channels: {1: 1234.5}}\n", 0.04);  // PPM after the first SBUS frame
    TestSink sink;
    Scheduler sched;
    I2cBus i2c1;
    Stm32f072 chip(sink, sched, i2c1, test_host());
    chip.system_reset(0, Stm32f0Rcc::ResetCause::PowerOn);
    const auto wr = [&](uint32_t a, uint32_t v) { chip.write(a, 4, v, 0); };
    wr(kRccAhbEnr, 0x14u | (1u << 17));  // IOPAEN (SRAM, FLITF as at reset)
    wr(kRccApb1Enr, 1u << 17);            // USART2EN
    wr(kGpioa + gpio::MODER, 2u << 6);    // PA3 alternate function ...
    wr(kGpioa + gpio::AFRL, 1u << 12);    // ... AF1: USART2_RX
    Stm32f0Usart &u = *chip.usart(2);
    using namespace usart;
    u.write(BRR, 4, 80, 0);  // 8 MHz HSI / 100000
    u.write(CR2, 4, STOPBITS.put(0, 2) | RXINV.bit(), 0);
    u.write(CR1, 4, M0.bit() | PCE.bit() | RE.bit(), 0);
    u.write(CR1, 4, M0.bit() | PCE.bit() | RE.bit() | UE.bit(), 0);
    InputDriver d(c.inputs, chip, sink);
    d.start(sched);
    const std::vector<uint8_t> &frame = c.inputs.sends[0].bytes;
    const Time start = 2'000'000, byte_ns = 120'000;  // 12 bits at 100 kbaud
    for (size_t i = 0; i < frame.size(); ++i) {
        const Time due = start + static_cast<Time>(i + 1) * byte_ns;
        sched.run_due(due - 1);
        EXPECT_FALSE(RXNE.on(u.read(ISR, 4, due - 1))) << "byte " << i << " before its stop bits end";
        sched.run_due(due);
        const uint32_t isr = u.read(ISR, 4, due);
        EXPECT_TRUE(RXNE.on(isr)) << "byte " << i << " at " << due;
        EXPECT_FALSE(PE.on(isr) || FE.on(isr) || NF.on(isr)) << "byte " << i;
        const uint32_t rdr = u.read(RDR, 4, due);
        EXPECT_EQ(rdr & 0xFFu, frame[i]) << "byte " << i;
        EXPECT_EQ((rdr >> 8) & 1u, parity_bit(frame[i], 8, UartFrame::Parity::even) ? 1u : 0u) << "RDR's bit 8: the even parity bit";
    }
    EXPECT_EQ(rc::unpack_channels(&frame[1])[0], 1792);
    const PinInput &ppm = c.inputs.pins[0];
    int64_t worst_pin_ns = 0;
    for (size_t k = 0; k < 18; ++k) {
        const Time t = static_cast<Time>(ppm.edges_ns[k]);
        sched.run_due(t - 1);
        const unsigned before = chip.gpio[0]->input_levels() & 1u;
        sched.run_due(t);
        const unsigned after = chip.gpio[0]->input_levels() & 1u;
        if (before == after || after != (k % 2 == 0 ? 1u : 0u)) worst_pin_ns = 1;  // not at its ns
    }
    EXPECT_EQ(worst_pin_ns, 0) << "each PPM edge at the pin at the ns the case asks";
    EXPECT_EQ(ppm.edges_ns[2] - ppm.edges_ns[0], 1'234'500);
}

// The same SBUS byte on a USART left at 8N1 without RXINV is no frame at all: the receiver
// sees the inverted line's idle as a start bit held low, and reports it (FE), as silicon would.
TEST(RcInputs, SbusOnAnUninvertedReceiverIsAFramingError) {
    TestSink sink;
    Scheduler sched;
    Stm32f0Usart u{"USART2", sink, sched, [](bool) {}, [] { return uint64_t{8'000'000}; }};
    using namespace usart;
    u.write(BRR, 4, 80, 0);
    u.write(CR1, 4, RE.bit() | UE.bit(), 0);
    UartFrame f;
    f.data = 0x0F;
    f.parity = UartFrame::Parity::even;
    f.stop_bits = 2;
    f.inverted = true;
    u.receive_frame(120'000, f, 100000);
    EXPECT_TRUE(FE.on(u.read(ISR, 4, 120'000)));
}

// RM0091 27.8.8 IDLE needs a whole idle frame after a stop bit: bytes sent back to back (an
// SBUS frame's 25) leave none, whether the USART's own IDLE deadline or the next byte's
// delivery (at its end, the same instant) is served first. IDLE rises after the last byte.
TEST(RcInputs, NoIdleLineBetweenBackToBackBytes) {
    TestSink sink;
    Scheduler sched;
    Stm32f0Usart u{"USART2", sink, sched, [](bool) {}, [] { return uint64_t{48'000'000}; }};
    using namespace usart;
    u.write(BRR, 4, 480, 0);
    u.write(CR2, 4, STOPBITS.put(0, 2) | RXINV.bit(), 0);
    const uint32_t cr1 = M0.bit() | PCE.bit() | RE.bit() | RXNEIE.bit() | IDLEIE.bit();
    u.write(CR1, 4, cr1, 0);
    u.write(CR1, 4, cr1 | UE.bit(), 0);
    UartFrame f;
    f.data = 0x0F;
    f.parity = UartFrame::Parity::even;
    f.stop_bits = 2;
    f.inverted = true;
    Time t = 0;
    int idles = 0;
    for (int i = 0; i < 5; ++i) {
        t += 120'000;
        sched.run_due(t);  // the USART's own events first
        u.receive_frame(t, f, 100000);
        if (IDLE.on(u.read(ISR, 4, t))) ++idles;
        u.read(RDR, 4, t);
    }
    EXPECT_EQ(idles, 0);
    sched.run_due(t + 120'001);
    EXPECT_TRUE(IDLE.on(u.read(ISR, 4, t + 120'001))) << "a frame of idle line after the last byte";
}

// An independent decoder on the bench's SBUS wire: the frame of a case, each byte as the
// bench's transmitter puts it on the pin (UartFrame::wire_bits, 8E2, the line inverted), sampled
// at 1 MHz and decoded by sigrok-cli's uart decoder (100000 baud, even parity, RX inverted):
// the same 25 bytes, no parity error. Skipped where sigrok-cli is not installed (./hilbench setup installs it).
TEST(RcInputs, SigrokDecodesTheBenchsSbusWire) {
    if (std::system("sigrok-cli --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "sigrok-cli not installed";
    const Case c = parse("board: paper-rig-rc-sbus\ninputs:\n  - {at_s: 0, rc: sbus, usart: usart2, channels: {1: 1000, 2: 2000, 16: 1234}}\n");
    const std::vector<uint8_t> &bytes = c.inputs.sends[0].bytes;
    const SerialPort &p = c.inputs.ports[0];
    constexpr int kSamplesPerBit = 10;  // 1 MHz at 100 kbaud
    std::string samples(20 * kSamplesPerBit, static_cast<char>(p.inverted ? 0 : 1));  // idle line
    for (uint8_t b : bytes) {
        UartFrame f;
        f.data = b;
        f.parity = UartFrame::Parity::even;
        f.stop_bits = p.stop_bits;
        f.inverted = p.inverted;
        for (uint8_t bit : f.wire_bits()) samples.append(kSamplesPerBit, static_cast<char>(bit ^ (f.inverted ? 1 : 0)));
    }
    samples.append(20 * kSamplesPerBit, static_cast<char>(p.inverted ? 0 : 1));
    const std::string file = "/tmp/hil_unit_rc_sbus.bin", out = "/tmp/hil_unit_rc_sbus.txt";
    {
        FILE *fp = std::fopen(file.c_str(), "wb");
        ASSERT_NE(fp, nullptr);
        std::fwrite(samples.data(), 1, samples.size(), fp);
        std::fclose(fp);
    }
    const std::string cmd = "sigrok-cli -I binary:numchannels=1:samplerate=1000000 -i " + file +
                            " -P uart:rx=0:baudrate=100000:parity=even:stop_bits=1.5:invert_rx=yes -A uart=rx-data:rx-parity-err > " + out;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<uint8_t> decoded;
    std::string errors;
    FILE *fp = std::fopen(out.c_str(), "r");
    ASSERT_NE(fp, nullptr);
    char line[128];
    while (std::fgets(line, sizeof line, fp)) {
        unsigned v = 0;
        if (std::sscanf(line, "uart-1: %2x", &v) == 1 && std::strlen(line) <= 12) decoded.push_back(static_cast<uint8_t>(v));
        else errors += line;
    }
    std::fclose(fp);
    ASSERT_EQ(decoded, bytes);
    EXPECT_TRUE(errors.empty()) << errors;
    EXPECT_EQ(rc::unpack_channels(&decoded[1])[15], rc::value_from_us(1234));
}
