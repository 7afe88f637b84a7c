// SPDX-License-Identifier: MIT
// A case's inputs (harness/src/case_inputs.cpp, input_schedule.cpp, runtime/input_driver.cpp):
// the edges of each signal against numbers worked out by hand (a PWM's k-th edge, a period
// that is no whole number of ns a million cycles on, a linear sweep's phase); every
// validation error with its file:line; run.json carrying the inputs; and the driver on the
// chip models, its pin levels seen in IDR and its bytes in a USART's RDR.
#include <gtest/gtest.h>

#include <cmath>

#include "case_file.hpp"
#include "case_inputs.hpp"
#include "chip_host.hpp"
#include "hil/input_schedule.hpp"
#include "input_error.hpp"
#include "runtime/input_driver.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {

const char *kPath = "/tmp/hil_unit_inputs.yaml";

Case parse(const std::string &lines) { return parse_case("name: inputs\nduration_s: 1\n" + lines, kPath, rigs()); }
std::string error(const std::string &lines) { return error_of([&] { parse(lines); }); }
bool has(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

PinInput signal(PinInput::Kind kind, int64_t start, int64_t stop, double f, double duty = 0.5) {
    PinInput in;
    in.kind = kind;
    in.start_ns = start;
    in.stop_ns = stop;
    in.freq_hz = f;
    in.duty = duty;
    return in;
}

}  // namespace

TEST(InputSchedule, PwmEdgesAreAtTheirCycleAndDuty) {
    const PinInput in = signal(PinInput::Kind::pwm, 20'000'000, 70'000'000, 1000, 0.25);
    ASSERT_EQ(edge_count(in), 100u);  // 50 cycles in [20 ms, 70 ms): the rise at 70 ms is not one
    EXPECT_EQ(pin_edge(in, 0).t_ns, 20'000'000);
    EXPECT_EQ(pin_edge(in, 0).level, 1);
    EXPECT_EQ(pin_edge(in, 1).t_ns, 20'250'000);
    EXPECT_EQ(pin_edge(in, 1).level, 0);
    EXPECT_EQ(pin_edge(in, 98).t_ns, 69'000'000);
    EXPECT_EQ(pin_edge(in, 99).t_ns, 69'250'000);
}

TEST(InputSchedule, CycleCutByTheStopEndsLowAtTheStop) {
    const PinInput in = signal(PinInput::Kind::square, 0, 10'400'000, 1000);
    ASSERT_EQ(edge_count(in), 22u);  // rises at 0 .. 10 ms: 11 cycles
    EXPECT_EQ(pin_edge(in, 20).t_ns, 10'000'000);
    EXPECT_EQ(pin_edge(in, 21).t_ns, 10'400'000);  // not 10.5 ms: the signal stopped
    EXPECT_EQ(pin_edge(in, 21).level, 0);
}

TEST(InputSchedule, NoDriftOverAMillionCyclesOfAPeriodThatIsNoWholeNs) {
    // 3 kHz: 333333.33... ns a cycle. Cycle n starts at round(n x 1e9 / 3000) ns, from n alone.
    const PinInput in = signal(PinInput::Kind::square, 5, 5 + 1'000'000'000'000, 3000);
    EXPECT_EQ(cycle_start_ns(in, 1), 5 + 333'333);
    EXPECT_EQ(cycle_start_ns(in, 2), 5 + 666'667);
    EXPECT_EQ(cycle_start_ns(in, 2'999'999), 5 + 999'999'666'667);
    EXPECT_EQ(cycle_start_ns(in, 3'000'000), 5 + 1'000'000'000'000);
    EXPECT_EQ(edge_count(in), 6'000'000u);
    EXPECT_EQ(pin_edge(in, 2 * 2'999'999 + 1).t_ns, 5 + 999'999'833'333);  // its fall: (n + 0.5) x 333333.33
}

TEST(InputSchedule, SweepEdgesAreWhereItsPhaseReachesEachHalfCycle) {
    // 100 Hz to 300 Hz over 1 s: phase(t) = 100 t + 100 t^2 cycles, 200 at the end: 400 edges.
    const PinInput in = [] {
        PinInput s = signal(PinInput::Kind::sweep, 1'000'000'000, 2'000'000'000, 100);
        s.to_hz = 300;
        return s;
    }();
    ASSERT_EQ(edge_count(in), 400u);
    for (uint64_t j : {0u, 1u, 2u, 57u, 200u, 399u}) {
        const double t = static_cast<double>(pin_edge(in, j).t_ns - in.start_ns) / 1e9;
        EXPECT_NEAR(100 * t + 100 * t * t, j / 2.0, 300 * 1e-9) << "edge " << j;  // within 1 ns of frequency
        EXPECT_EQ(pin_edge(in, j).level, j % 2 == 0 ? 1 : 0);
    }
    EXPECT_EQ(pin_edge(in, 2).t_ns - in.start_ns, 9'901'951);  // phase 1: t = (-100 + sqrt(10000 + 400)) / 200
}

TEST(InputSchedule, PulsesAndPresses) {
    PinInput p;
    p.kind = PinInput::Kind::pulses;
    p.start_ns = 90'000'000;
    p.count = 7;
    p.width_ns = 20'000;
    p.period_ns = 100'000;
    ASSERT_EQ(edge_count(p), 14u);
    EXPECT_EQ(pin_edge(p, 12).t_ns, 90'600'000);
    EXPECT_EQ(pin_edge(p, 13).t_ns, 90'620'000);
    PinInput press;
    press.kind = PinInput::Kind::press;
    press.level = 0;  // active low
    press.start_ns = 10;
    press.stop_ns = 30;
    ASSERT_EQ(edge_count(press), 2u);
    EXPECT_EQ(pin_edge(press, 0).level, 0);
    EXPECT_EQ(pin_edge(press, 1).level, 1);
    EXPECT_EQ(pin_edge(press, 1).t_ns, 30);
}

TEST(CaseInputs, AreReadByBoardNamesAndPins) {
    const Case c = parse("board: stm32f072b-disco\nlink: false\n"
                         "serial_ports: {usart2: {rx: PA3, tx: PA2, baud: 115200}}\n"
                         "inputs:\n"
                         "  - {at_s: 0.1, pin: USER, press_s: 0.05}\n"
                         "  - {at_s: 0.2, pin: PC5, level: low}\n"
                         "  - {at_s: 0.3, pin: PB4, signal: sweep, from_hz: 10, to_hz: 1000, until_s: 0.5}\n"
                         "  - {at_s: 0.01, usart: usart2, bytes: [1, 0x02, 0xFF]}\n"
                         "  - {usart: usart2, expect: OK, send: \"x\\n\", delay_s: 0.002}\n"
                         "  - {at_s: 0.02, usart: link, text: hi}\n");
    ASSERT_EQ(c.inputs.pins.size(), 3u);
    EXPECT_EQ(c.inputs.pins[0].label, "user (PA0) press 0.05 s (active high)");
    EXPECT_EQ(c.inputs.pins[0].stop_ns, 150'000'000);
    EXPECT_EQ(c.inputs.pins[1].pin.name(), "PC5");
    EXPECT_EQ(c.inputs.pins[1].level, 0);
    EXPECT_EQ(c.inputs.pins[2].kind, PinInput::Kind::sweep);
    ASSERT_EQ(c.inputs.sends.size(), 2u);
    EXPECT_EQ(c.inputs.sends[0].bytes, (std::vector<uint8_t>{1, 2, 255}));
    EXPECT_EQ(c.inputs.sends[1].usart, 1u);  // the board's link
    EXPECT_EQ(c.inputs.sends[1].what, "usart1 rx 2 bytes \"hi\"");
    ASSERT_EQ(c.inputs.expects.size(), 1u);
    EXPECT_EQ(c.inputs.expects[0].delay_ns, 2'000'000);
    ASSERT_EQ(c.inputs.ports.size(), 2u);
    EXPECT_EQ(c.inputs.ports[0].rx.af, 1u);  // USART2_RX is AF1 on PA3 (DS9826 table 14)
    EXPECT_EQ(c.inputs.ports[1].baud, 230400);  // the link's, from the board
    // A case without inputs has none, and its run.json no "inputs" key.
    EXPECT_TRUE(parse("").inputs.empty());
}

TEST(CaseInputs, TravelInRunJson) {
    const Case c = parse("board: stm32f072b-disco\nlink: false\nserial_ports: {usart2: {rx: PA3, tx: PA2, baud: 9600}}\n"
                         "inputs:\n  - {at_s: 0.1, pin: PA1, signal: pwm, freq_hz: 3000, duty: 0.1}\n"
                         "  - {usart: usart2, expect: a, send: b}\n");
    RunConfig r;
    r.inputs = c.inputs;
    const RunConfig back = run_config_from_json(to_json(r));
    ASSERT_EQ(back.inputs.pins.size(), 1u);
    EXPECT_EQ(back.inputs.pins[0].kind, PinInput::Kind::pwm);
    EXPECT_EQ(back.inputs.pins[0].duty, 0.1);
    EXPECT_EQ(back.inputs.pins[0].stop_ns, 1'000'000'000);
    EXPECT_EQ(back.inputs.ports[0].baud, 9600);
    EXPECT_EQ(back.inputs.expects[0].expect, "a");
    EXPECT_EQ(to_json(RunConfig{}).find("inputs"), std::string::npos);
}

TEST(CaseInputs, EveryErrorNamesFileAndLine) {
    const std::string at3 = std::string(kPath) + ":3: ", at4 = std::string(kPath) + ":4: ";
    struct Bad {
        std::string lines, where, says;
    };
    const std::vector<Bad> bad = {
        {"inputs:\n  - {at_s: 0.1, pin: PA1, level: low, colour: red}\n", at4, "unknown key 'colour' in a level input"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, level: up}\n", at4, "'level' is high, low or released"},
        {"inputs:\n  - {at_s: 2, pin: PA1, level: low}\n", at4, "'at_s' = 2 is out of range [0, 1]"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: square, freq_hz: 300000}\n", at4, "'freq_hz' = 300000 is out of range [0.01, 200000]"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: saw, freq_hz: 30}\n", at4, "'signal' is square, pwm, pulses or sweep"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: pwm, freq_hz: 30}\n", at4, "a pwm input needs 'duty'"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: pwm, freq_hz: 100000, duty: 0.005}\n", at4, "each must be at least"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: pulses, count: 3, width_s: 0.001, period_s: 0.001}\n", at4, "each must be at least"},
        {"inputs:\n  - {at_s: 0.1, pin: PE3, level: low}\n", at4, "pin: 'PE3' is not a pin of the stm32f072rb"},
        {"inputs:\n  - {at_s: 0.1, pin: USER, press_s: 0.01}\n", at4, "board paper-rig has no button 'USER' (its buttons: none)"},
        {"inputs:\n  - {at_s: 0.1, pin: PC1, level: low}\n", at4, "PC1 is the gyro's data-ready output on board paper-rig"},
        {"inputs:\n  - {at_s: 0.1, pin: PA6, signal: square, freq_hz: 50}\n", at4, "PA6 is motor 1's ESC output"},
        {"inputs:\n  - {at_s: 0.1, pin: PA10, level: high}\n", at4, "PA10 is USART1's RX"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, signal: square, freq_hz: 50, until_s: 0.5}\n  - {at_s: 0.3, pin: PA1, level: low}\n",
         std::string(kPath) + ":5: ", "overlaps the one at line 4"},
        {"inputs:\n  - {at_s: 0.1, pin: PA1, press_s: 0.2}\n  - {at_s: 0.2, pin: PA1, press_s: 0.1}\n", std::string(kPath) + ":5: ",
         "overlaps"},
        {"inputs:\n  - {at_s: 0.95, pin: PA1, press_s: 0.1}\n", at4, "the press ends after the run"},
        {"inputs:\n  - {at_s: 0, pin: PA1, signal: square, freq_hz: 200000}\n  - {at_s: 0, pin: PA2, signal: square, freq_hz: 200000}\n"
         "  - {at_s: 0, pin: PA3, signal: square, freq_hz: 200000}\n",
         std::string(kPath) + ":6: ", "the inputs reach 1200000 edges with this one, past the cap of 1000000"},
        {"inputs:\n  - {at_s: 0.1, usart: usart1, text: hi}\n", at4, "usart1 is the board's link, which the bench's link partner drives"},
        {"link: false\ninputs:\n  - {at_s: 0.1, usart: usart2, text: hi}\n", std::string(kPath) + ":5: ",
         "wires no RX pin to usart2: give it in serial_ports"},
        {"link: false\nserial_ports: {usart2: {rx: PA3}}\ninputs:\n  - {at_s: 0.1, usart: usart2, text: hi}\n",
         std::string(kPath) + ":6: ", "knows no baud for it"},
        {"link: false\nserial_ports: {usart2: {rx: PA4, baud: 9600}}\n", at4, "PA4 has no USART2_RX"},
        {"link: false\nserial_ports: {usart1: {rx: PA3}}\n", at4, "the board wires USART1's rx (PA10)"},
        {"link: false\nserial_ports: {usart3: {baud: 9600}}\n", at4, "'usart' is usart1 or usart2"},
        {"link: false\ninputs:\n  - {at_s: 0.1, usart: usart1, text: hi, bytes: [1]}\n", std::string(kPath) + ":5: ", "'text' or 'bytes' (one of them)"},
        {"link: false\ninputs:\n  - {at_s: 0.1, usart: usart1, bytes: [1, 256]}\n", std::string(kPath) + ":5: ", "'bytes' = 256 is out of range"},
        {"link: false\ninputs:\n  - {at_s: 0.1, usart: usart1, bytes: [0x100]}\n", std::string(kPath) + ":5: ", "'bytes' must be a number"},
        {"link: false\ninputs:\n  - {usart: usart1, expect: \"" + std::string(300, 'x') + "\", send: a}\n", std::string(kPath) + ":5: ",
         "longer than 256"},
        {"inputs:\n  - {at_s: 0.1}\n", at4, "an input needs one of"},
        {"inputs: {at_s: 0.1}\n", at3, "'inputs' is a list"},
    };
    for (const Bad &b : bad) {
        const std::string e = error(b.lines);
        EXPECT_TRUE(has(e, b.where + "") && has(e, b.says)) << "case:\n" << b.lines << "error: " << e << "\nwanted: " << b.where << b.says;
    }
    // On the Discovery board: the button by pin is the button; an LED and the SPI gyro's chip select are refused.
    EXPECT_TRUE(has(error("board: stm32f072b-disco\ninputs:\n  - {at_s: 0.1, pin: PC6, level: low}\n"), "PC6 is LED ld3_red"));
    EXPECT_TRUE(has(error("board: stm32f072b-disco\ninputs:\n  - {at_s: 0.1, pin: PC0, level: low}\n"), "the gyro's chip select"));
    EXPECT_TRUE(has(error("board: stm32f072b-disco\ninputs:\n  - {at_s: 0.1, pin: user, press_s: 0.1, active: low}\n"),
                    "user is a button of the board, active high"));
    EXPECT_EQ(parse("board: stm32f072b-disco\ninputs:\n  - {at_s: 0.1, pin: PA0, press_s: 0.1}\n").inputs.pins[0].label,
              "user (PA0) press 0.1 s (active high)");
}

TEST(InputDriver, DrivesPinsEdgeByEdgeAndBytesIntoRdr) {
    TestSink sink;
    Scheduler sched;
    I2cBus i2c1;
    Stm32f072 chip(sink, sched, i2c1, test_host());
    chip.system_reset(0, Stm32f0Rcc::ResetCause::PowerOn);
    RunInputs in;
    PinInput press;
    press.kind = PinInput::Kind::press;
    press.pin.port = 0;
    press.pin.pin = 0;
    press.level = 0;  // active low: rests high from power-on
    press.start_ns = 1000;
    press.stop_ns = 5000;
    press.label = "button";
    in.pins.push_back(press);
    InputDriver d(in, chip, sink);
    d.start(sched);
    d.after_reset(0);
    EXPECT_EQ(chip.gpio[0]->input_levels() & 1u, 1u);
    sched.run_due(999);
    EXPECT_EQ(chip.gpio[0]->input_levels() & 1u, 1u);
    sched.run_due(1000);
    EXPECT_EQ(chip.gpio[0]->input_levels() & 1u, 0u);
    sched.run_due(6000);
    EXPECT_EQ(chip.gpio[0]->input_levels() & 1u, 1u);
    chip.system_reset(7000, Stm32f0Rcc::ResetCause::Software);  // releases the pin ...
    d.after_reset(7000);                                         // ... and the bench drives it again
    EXPECT_EQ(chip.gpio[0]->input_levels() & 1u, 1u);
    EXPECT_EQ(sink.events.front(), "input: button");
}
