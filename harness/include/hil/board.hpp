// SPDX-License-Identifier: MIT
// A board's wiring as the bench uses it: which pin, block and alternate function carries
// each ESC, sensor, bus and USART. Loaded and checked from a board file (boards/*.yaml,
// harness/src/board_file.cpp), carried to the emulator in run.json; the session wires
// the chip models, the sensors and the rig from it and from nothing else.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hil {

struct BoardPin {
    int port = -1;     // 0 = A ... 5 = F; -1: not wired
    unsigned pin = 0;  // 0..15
    unsigned af = 0;   // the alternate function (DS9826 tables 14-15); 0 for a pin used as GPIO
    bool wired() const { return port >= 0; }
    std::string name() const { return wired() ? std::string("P") + static_cast<char>('A' + port) + std::to_string(pin) : "-"; }
};

// An ESC input: a timer channel's output on a pin, and the rig motor it drives.
struct EscWiring {
    unsigned motor = 0;    // 1..4, the rig's motor
    unsigned timer = 0;    // TIMn
    unsigned channel = 0;  // 1..4
    BoardPin pin;
    std::string protocol = "pwm";  // pwm, oneshot125, oneshot42, multishot, dshot150/300/600 (runtime/esc_protocol.hpp)
};

// A sensor chip: its role (what fault targets and events call it), the chip, where it sits.
struct SensorWiring {
    std::string role;      // gyro | accel | mag
    std::string chip;      // l3gd20 | lsm303dlhc-accel | lsm303dlhc-mag
    std::string bus;       // i2c1 | i2c2 | spi1 | spi2
    unsigned address = 0;  // I2C 7-bit address (0 on SPI)
    BoardPin cs;           // SPI chip select, a GPIO output (low selects)
    BoardPin data_ready;   // the pin the chip's data-ready output drives (L3GD20 DRDY/INT2, LSM303DLHC INT1)
    std::vector<std::pair<std::string, BoardPin>> other_pins;  // wired but not driven by the model (L3GD20 INT1)
    // Mounting: chip axis i reads board axis axes[i] (1 = X, 2 = Y, 3 = Z, negative: reversed).
    std::array<int, 3> axes = {1, 2, 3};
};

// The pins of a bus the board wires (I2C: scl, sda; SPI: sck, miso, mosi).
struct BusWiring {
    std::string bus;  // i2c1 | i2c2 | spi1 | spi2
    BoardPin scl, sda, sck, miso, mosi;
};

struct UsartWiring {
    unsigned usart = 0;  // USARTn; 0: none
    BoardPin tx, rx;
    double baud = 230400;
};

// The RC receiver the flight firmware takes its reference from (board key rc_input): its
// protocol on a USART's RX, the channel that carries the reference, and the angles at 1000
// and 2000 us. protocol empty: none (the reference comes over the link).
struct RcInputWiring {
    std::string protocol;  // "" | sbus
    unsigned usart = 0;
    BoardPin rx;
    unsigned reference_channel = 0;  // 1..16
    double range_min_rad = 0, range_max_rad = 0;
};

struct NamedPin {
    std::string name;
    BoardPin pin;
    bool active_high = true;
};

// An analog input (an ADC_INx pin) and what outside the chip drives it: nothing (the pin
// floats), the flight battery through a divider, or a fixed voltage.
struct AnalogInput {
    std::string name;
    BoardPin pin;
    enum class Source { none, battery, fixed } source = Source::none;
    double gain = 0;   // battery: pin volts per pack volt (a divider, 0 < gain <= 1)
    double volts = 0;  // fixed: the pin's voltage
};

struct Board {
    std::string name, description, mcu;
    std::string file;        // where it was loaded from (reports)
    uint64_t crystal_hz = 0; // HSE crystal on OSC_IN/OSC_OUT; 0: none fitted
    std::vector<EscWiring> escs;
    std::vector<SensorWiring> sensors;
    std::vector<BusWiring> buses;
    UsartWiring link;        // the bench's link partner
    UsartWiring console;     // what console.txt records (default: the link's USART)
    std::vector<NamedPin> leds, buttons, debug;
    std::vector<AnalogInput> analog;
    RcInputWiring rc_input;  // the harness's only (board header, case inputs): not in run.json

    const SensorWiring *sensor(const std::string &role) const {
        for (const auto &s : sensors)
            if (s.role == role) return &s;
        return nullptr;
    }
    const BusWiring *bus(const std::string &name) const {
        for (const auto &b : buses)
            if (b.bus == name) return &b;
        return nullptr;
    }
};

// The bundle file of every byte the firmware sent on the link USART (uart1_tx.tsv on USART1).
inline std::string link_tx_file(const Board &b) { return "uart" + std::to_string(b.link.usart ? b.link.usart : 1) + "_tx.tsv"; }

}  // namespace hil
