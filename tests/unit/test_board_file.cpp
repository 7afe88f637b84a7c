// SPDX-License-Identifier: MIT
// Board files (issue 15): every pin checked against the STM32F072's alternate-function
// table as the datasheet gives it (DS9826 tables 14-15, boards/mcu/stm32f072rb.yaml), and
// every wiring mistake an error naming the file, the line and what is at fault.
#include <gtest/gtest.h>
#include <unistd.h>

#include "board_file.hpp"
#include "board_header.hpp"
#include "input_error.hpp"
#include "temp_file.hpp"

using namespace hil;

namespace {
const std::string kBoards = std::string(HIL_SOURCE_DIR) + "/boards";

// The paper rig's board with one line replaced (or appended when `from` is empty).
std::string board_text(const std::string &from = "", const std::string &to = "") {
    std::string t = R"(name: test-board
mcu: stm32f072rb
crystal_hz: 8000000
escs:
  - {motor: 1, timer: tim3, channel: 1, pin: PA6}
  - {motor: 2, timer: tim3, channel: 2, pin: PA7}
  - {motor: 3, timer: tim3, channel: 3, pin: PB0}
  - {motor: 4, timer: tim3, channel: 4, pin: PB1}
buses:
  i2c1: {scl: PB6, sda: PB7}
sensors:
  gyro: {chip: l3gd20, bus: i2c1, address: 0x6B, drdy: PC1}
  accel: {chip: lsm303dlhc-accel, bus: i2c1, address: 0x19, int1: PC2}
  mag: {chip: lsm303dlhc-mag, bus: i2c1, address: 0x1E}
link: {usart: usart1, tx: PA9, rx: PA10}
debug_pins: {swdio: PA13, swclk: PA14}
)";
    if (from.empty()) return t + to;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
}
// Each its own file: ctest runs these tests side by side.
Board load(const std::string &text) {
    static int n = 0;
    const std::string name = "board_" + std::to_string(getpid()) + "_" + std::to_string(++n) + ".yaml";
    return load_board(write_temp(name, text), kBoards);
}
std::string error(const std::string &text) { return error_of([&] { load(text); }); }
}  // namespace

TEST(BoardFile, ThePaperRigAsTheHarnessWiredIt) {
    const Board b = load_board(kBoards + "/paper-rig.yaml", kBoards);
    ASSERT_EQ(b.escs.size(), 4u);
    EXPECT_EQ(b.escs[2].timer, 3u);
    EXPECT_EQ(b.escs[2].pin.name(), "PB0");
    EXPECT_EQ(b.escs[2].pin.af, 1u);  // DS9826 table 15: PB0 AF1 = TIM3_CH3
    EXPECT_EQ(b.sensor("gyro")->address, 0x6Bu);
    EXPECT_EQ(b.sensor("gyro")->data_ready.name(), "PC1");
    EXPECT_EQ(b.link.usart, 1u);
    EXPECT_EQ(b.link.rx.af, 1u);  // table 14: PA10 AF1 = USART1_RX
    EXPECT_EQ(b.crystal_hz, 8000000u);
}

// The alternate function comes from the datasheet's table, not from the board file.
TEST(BoardFile, AlternateFunctionsAreTheDatasheets) {
    const Board relocated = load_board(kBoards + "/relocated.yaml", kBoards);
    EXPECT_EQ(relocated.escs[0].pin.af, 2u);   // table 14: PA8 AF2 = TIM1_CH1
    EXPECT_EQ(relocated.link.tx.af, 1u);       // PA2 AF1 = USART2_TX
    EXPECT_EQ(relocated.bus("i2c2")->scl.af, 1u);  // table 15: PB10 AF1 = I2C2_SCL
    const Board disco = load_board(kBoards + "/stm32f072b-disco.yaml", kBoards);
    EXPECT_EQ(disco.bus("spi2")->sck.af, 0u);  // PB13 AF0 = SPI2_SCK
    EXPECT_EQ(disco.escs[0].pin.af, 2u);       // PA15 AF2 = TIM2_CH1_ETR
    EXPECT_EQ(disco.sensor("gyro")->cs.name(), "PC0");
    EXPECT_EQ(disco.crystal_hz, 0u);
    // I2C2 also sits on PB13/PB14 at AF5 (table 15): the same signal, another AF.
    const Board alt = load(board_text("buses:\n  i2c1: {scl: PB6, sda: PB7}\n", "buses:\n  i2c1: {scl: PB6, sda: PB7}\n  i2c2: {scl: PB13, sda: PB14}\n"));
    EXPECT_EQ(alt.bus("i2c2")->scl.af, 5u);
}

TEST(BoardFile, WiringMistakesAreErrorsNamingTheLine) {
    // A pin used twice: the second use names the first and its line.
    EXPECT_NE(error(board_text("pin: PB1}", "pin: PA6}")).find(":8: motor 4's ESC: PA6 is already motor 1's ESC (line 5)"), std::string::npos);
    // An AF the pin lacks (PA5 has no TIM3 channel) and a given AF that is not the table's.
    EXPECT_NE(error(board_text("pin: PA6}", "pin: PA5}")).find("PA5 has no TIM3_CH1"), std::string::npos);
    EXPECT_NE(error(board_text("pin: PA6}", "pin: PA6, af: 2}")).find("TIM3_CH1 is AF1 on PA6, not AF2"), std::string::npos);
    // A sensor on a bus the board does not wire, a chip on a bus it cannot use.
    EXPECT_NE(error(board_text("mag: {chip: lsm303dlhc-mag, bus: i2c1", "mag: {chip: lsm303dlhc-mag, bus: i2c2")).find("which the board does not wire"),
              std::string::npos);
    const std::string with_spi2 = board_text("  i2c1: {scl: PB6, sda: PB7}\n", "  i2c1: {scl: PB6, sda: PB7}\n  spi2: {sck: PB13, miso: PB14, mosi: PB15}\n");
    EXPECT_NE(error(with_spi2.substr(0, with_spi2.find("  accel:")) + "  accel: {chip: lsm303dlhc-accel, bus: spi2, cs: PC3}\n" +
                    with_spi2.substr(with_spi2.find("  mag:")))
                  .find("a lsm303dlhc-accel has no SPI interface"),
              std::string::npos);
    // The datasheets' addresses, and no two devices at one address.
    EXPECT_NE(error(board_text("address: 0x19", "address: 0x18")).find("answers at 0x19"), std::string::npos);
    EXPECT_EQ(error(board_text("address: 0x6B", "address: 0x6A")), "");  // SDO low
    // The accelerometer and magnetometer are one package, on one bus.
    const std::string two_buses = board_text("  i2c1: {scl: PB6, sda: PB7}\n", "  i2c1: {scl: PB6, sda: PB7}\n  i2c2: {scl: PB10, sda: PB11}\n");
    EXPECT_NE(error(two_buses.substr(0, two_buses.find("  mag:")) + "  mag: {chip: lsm303dlhc-mag, bus: i2c2, address: 0x1E}\n" +
                    two_buses.substr(two_buses.find("link:")))
                  .find("one package on one bus"),
              std::string::npos);
    // The crystal takes PF0/PF1; SWD's pins are the debug port's.
    EXPECT_NE(error(board_text() + "leds: {red: PF0}\n").find("PF0 is OSC_IN"), std::string::npos);
    EXPECT_EQ(error(board_text("crystal_hz: 8000000", "crystal_hz: 0") + "leds: {red: PF0}\n"), "");
    EXPECT_NE(error(board_text() + "leds: {red: PA13}\n").find("PA13 is already debug_pins.swdio"), std::string::npos);
    EXPECT_NE(error(board_text("debug_pins: {swdio: PA13, swclk: PA14}\n", "leds: {red: PA13}\n")).find("PA13 is SWDIO"), std::string::npos);
    // Channels a timer lacks, a block the chip lacks or the bench does not model.
    EXPECT_NE(error(board_text("timer: tim3, channel: 1", "timer: tim14, channel: 2")).find("TIM14 has 1 channel, not 2"), std::string::npos);
    EXPECT_NE(error(board_text("usart: usart1", "usart: usart3")).find("USART3 is on the chip but the bench does not model it"), std::string::npos);
    EXPECT_NE(error(board_text("usart: usart1", "usart: usart9")).find("has no USART9"), std::string::npos);
    // Unknown keys, a pin not on the package, an analog input without an ADC channel.
    EXPECT_NE(error(board_text() + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
    EXPECT_NE(error(board_text("pin: PB1}", "pin: PE1}")).find("'PE1' is not a pin"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {vbat: PB6}\n").find("PB6 is already"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {vbat: PC13}\n").find("PC13 has no ADC input"), std::string::npos);
    EXPECT_EQ(error(board_text() + "analog: {vbat: PA1}\n"), "");
}

// An analog input's source: floating, the battery through a divider, or a fixed voltage.
TEST(BoardFile, AnalogSources) {
    const Board b = load(board_text() + "analog:\n  vbat: {pin: PA1, battery_gain: 0.1}\n  ref: {pin: PA4, volts: 1.2}\n  pot: PA5\n");
    ASSERT_EQ(b.analog.size(), 3u);
    EXPECT_EQ(b.analog[0].source, AnalogInput::Source::battery);
    EXPECT_DOUBLE_EQ(b.analog[0].gain, 0.1);
    EXPECT_EQ(b.analog[1].source, AnalogInput::Source::fixed);
    EXPECT_DOUBLE_EQ(b.analog[1].volts, 1.2);
    EXPECT_EQ(b.analog[2].source, AnalogInput::Source::none);
    EXPECT_EQ(b.analog[2].pin.name(), "PA5");
    EXPECT_NE(error(board_text() + "analog: {vbat: {pin: PA1, battery_gain: 0.1, volts: 1}}\n").find("not both"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {vbat: {pin: PA1, battery_gain: 0}}\n").find("above 0"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {vbat: {pin: PA1, battery_gain: 2}}\n").find("battery_gain"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {ref: {pin: PA1, volts: 5}}\n").find("volts"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {ref: {pin: PA1, ohms: 5}}\n").find("unknown key 'ohms'"), std::string::npos);
    EXPECT_NE(error(board_text() + "analog: {ref: {volts: 1}}\n").find("needs 'pin'"), std::string::npos);
}

TEST(BoardFile, TheFirmwareHeaderRefusesWhatTheFlightFirmwareCannotDrive) {
    const std::string header = board_header(load_board(kBoards + "/relocated.yaml", kBoards));
    EXPECT_NE(header.find("constexpr unsigned kEscTimer = 1;"), std::string::npos);
    EXPECT_NE(header.find("constexpr PinAf kEscPin[kEscCount] = {{0, 8, 2}, {0, 9, 2}, {0, 10, 2}, {0, 11, 2}};"), std::string::npos);
    EXPECT_NE(header.find("kLinkUsart = 2;"), std::string::npos);
    const std::string split = board_text("timer: tim3, channel: 4, pin: PB1", "timer: tim1, channel: 4, pin: PA11");
    EXPECT_NE(error_of([&] { board_header(load(split)); }).find("its four ESCs are on one timer"), std::string::npos);
}
