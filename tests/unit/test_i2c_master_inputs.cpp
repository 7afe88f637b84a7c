// SPDX-License-Identifier: MIT
// The case's i2c_master input (harness/src/case_inputs.cpp, runtime/input_driver.cpp): its keys
// checked with file:line, run.json carrying it (and not a word of it when a case has none), and
// the driver on the chip: the bench's master towards I2C1 as a slave at 0x42 once PB6/PB7 are
// routed to it, an event (nothing moved) before.
#include <gtest/gtest.h>

#include "case_file.hpp"
#include "chip_host.hpp"
#include "input_error.hpp"
#include "runtime/input_driver.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
const char *kPath = "/tmp/hil_unit_i2c_master.yaml";
Case parse(const std::string &lines) { return parse_case("name: i2c\nduration_s: 1\n" + lines, kPath, rigs()); }
std::string error(const std::string &lines) { return error_of([&] { parse(lines); }); }
bool has(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST(I2cMasterInput, IsReadWithTheBoardsBusPins) {
    const Case c = parse("inputs:\n  - {at_s: 0.5, i2c_master: i2c1, address: 0x42, write: [0x01, 2], read: 4, bus_hz: 400000}\n");
    ASSERT_EQ(c.inputs.i2c_masters.size(), 1u);
    const I2cMasterInput &m = c.inputs.i2c_masters[0];
    EXPECT_EQ(m.bus, 1u);
    EXPECT_EQ(m.scl.name(), "PB6");  // paper-rig: i2c1 {scl: PB6, sda: PB7}
    EXPECT_EQ(m.sda.name(), "PB7");
    EXPECT_EQ(m.at_ns, 500'000'000);
    EXPECT_EQ(m.address, 0x42);
    EXPECT_EQ(m.write, (std::vector<uint8_t>{1, 2}));
    EXPECT_EQ(m.read, 4u);
    EXPECT_EQ(m.bus_hz, 400000);
    EXPECT_EQ(m.stretch_timeout_ns, 25'000'000);
    EXPECT_EQ(m.what, "i2c_master I2C1 0x42 write 01 02 read 4 at 400000 Hz");
    const Case ten = parse("inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x3FF, address_bits: 10, stretch_timeout_s: 0.001}\n");
    EXPECT_TRUE(ten.inputs.i2c_masters[0].ten_bit);
    EXPECT_EQ(ten.inputs.i2c_masters[0].stretch_timeout_ns, 1'000'000);
}

TEST(I2cMasterInput, EveryErrorNamesFileAndLine) {
    const std::string at4 = std::string(kPath) + ":4: ";
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"inputs:\n  - {at_s: 0, i2c_master: i2c2, address: 0x42}\n", "board paper-rig does not wire i2c2"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c3, address: 0x42}\n", "'i2c_master' is i2c1 or i2c2"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x80}\n", "'address' is 0x80, out of its range [0, 127]"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 200}\n", "'address' = 200 is out of range [0, 127]"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, address_bits: 8}\n", "'address_bits' is 7 or 10"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, write: [0x100]}\n", "'write' is 0x100, out of its range [0, 255]"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, write: 3}\n", "'write' is a list of bytes"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, read: 257}\n", "'read' = 257 is out of range [0, 256]"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, read: 1.5}\n", "'read' is a whole number"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, bus_hz: 5e6}\n", "'bus_hz' = "},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, stretch_timeout_s: 0}\n", "'stretch_timeout_s' = 0 is out of range"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, text: hi}\n", "unknown key 'text' in a i2c_master input"},
        {"inputs:\n  - {at_s: 0, i2c_master: i2c1}\n", "a i2c_master input needs 'address'"},
    };
    for (const auto &[lines, says] : bad) {
        const std::string e = error(lines);
        EXPECT_TRUE(has(e, at4) && has(e, says)) << "case:\n" << lines << "error: " << e << "\nwanted: " << says;
    }
}

TEST(I2cMasterInput, TravelsInRunJsonOnlyWhenThere) {
    RunConfig r;
    r.inputs = parse("inputs:\n  - {at_s: 0.5, i2c_master: i2c1, address: 0x42, write: [7], read: 2}\n").inputs;
    const RunConfig back = run_config_from_json(to_json(r));
    ASSERT_EQ(back.inputs.i2c_masters.size(), 1u);
    EXPECT_EQ(back.inputs.i2c_masters[0].write, (std::vector<uint8_t>{7}));
    EXPECT_EQ(back.inputs.i2c_masters[0].sda.name(), "PB7");
    RunConfig plain;
    plain.inputs = parse("inputs:\n  - {at_s: 0.1, pin: PA1, level: low}\n").inputs;
    EXPECT_EQ(to_json(plain).find("i2c_masters"), std::string::npos) << "a case without one keeps its run.json as before";
}

TEST(I2cMasterInput, DriverMakesTheTransactionOnceThePinsAreRouted) {
    TestSink sink;
    Scheduler sched;
    I2cBus i2c1;
    Stm32f072 chip(sink, sched, i2c1, test_host());
    chip.system_reset(0, Stm32f0Rcc::ResetCause::PowerOn);
    const Case c = parse("inputs:\n  - {at_s: 0, i2c_master: i2c1, address: 0x42, read: 1}\n"
                         "  - {at_s: 0.001, i2c_master: i2c1, address: 0x42, read: 1}\n");
    InputDriver d(c.inputs, chip, sink);
    d.start(sched);
    sched.run_due(500'000);
    const auto w = [&](uint32_t a, uint32_t v, Time t) { chip.write(a, 4, v, t); };
    w(0x40021014u, (1u << 18) | 0x14u, 500'000);            // IOPBEN
    w(0x4002101Cu, 1u << 21, 500'000);                      // I2C1EN
    w(0x48000400u, 0xAu << 12, 500'000);                    // PB6, PB7 alternate
    w(0x48000420u, 0x11u << 24, 500'000);                   // AF1: I2C1_SCL, I2C1_SDA
    w(0x40005408u, (1u << 15) | (0x42u << 1), 500'000);     // OAR1: OA1EN, 0x42
    w(0x40005400u, 1u | (1u << 17), 500'000);               // PE, NOSTRETCH (nothing serves it here)
    w(0x40005428u, 0x5A, 500'000);                          // TXDR: the byte to send
    sched.run_due(2'000'000);
    std::vector<std::string> masters;
    for (const auto &e : sink.events)
        if (e.rfind("i2c_master: ", 0) == 0) masters.push_back(e);
    ASSERT_EQ(masters.size(), 2u);
    EXPECT_EQ(masters[0], "i2c_master: I2C1 0x42 not made: SCL/SDA are not routed to the bus's I2C pins");
    EXPECT_EQ(masters[1], "i2c_master: I2C1 0x42 read 5A");
    d.stop(sched);
}
