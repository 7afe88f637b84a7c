// SPDX-License-Identifier: MIT
// Board contract of the hilbench flight controller: clocks, the blocks the board wires,
// their IRQ and DMA channel numbers, and the pin map. Every board fact comes from the board
// file, through the header `hil board-header BOARD.yaml` generates (board_config.hpp); this
// file derives what the drivers need from it and refuses, at compile time, a wiring the
// firmware cannot drive. STM32F072RB: RM0091; alternate functions from the STM32F072
// datasheet's alternate-function tables (one per port).
#pragma once
#include <stdint.h>
#include "board_config.hpp"
#include "regs/gpio.hpp"

namespace board {

using Pin = board_config::PinAf;
constexpr bool wired(Pin pin) { return pin.port != board_config::kNoPort; }
constexpr bool valid(Pin pin) {
    return !wired(pin) || (pin.port < gpio::kPorts && pin.pin < gpio::kPinsPerPort && pin.af <= gpio::Afr::kAfMax);
}

// Clocks.
constexpr uint32_t kHsiHz = 8'000'000;       // RM0091 §6.2 HSI RC oscillator, the reset clock
constexpr uint32_t kHseHz = board_config::kHseHz;  // the crystal on OSC_IN/OSC_OUT; 0: none fitted
constexpr bool kHasCrystal = kHseHz != 0;
constexpr uint32_t kSysclkHz = 48'000'000;   // PLL: HSE / PREDIV x 12, or HSI / 2 x 12
constexpr uint32_t kPclkHz = kSysclkHz;      // AHB /1, APB /1
constexpr uint32_t kTimerClockHz = kPclkHz;  // APB prescaler 1: TIMCLK = PCLK (RM0091 §6.2)
constexpr uint32_t kLinkBaud = board_config::kLinkBaud;
// The RC receiver the attitude reference comes from (board file rc_input), or none: the link's.
constexpr bool kRcSbus = board_config::kRcProtocol == board_config::kRcSbus;
constexpr unsigned kRcUsart = board_config::kRcUsart;
static_assert(!kRcSbus || ((kRcUsart == 1 || kRcUsart == 2) && kRcUsart != board_config::kLinkUsart),
              "board file: the RC receiver needs USART1 or USART2, not the link's");
static_assert(!kRcSbus || (board_config::kRcReferenceChannel >= 1 && board_config::kRcReferenceChannel <= 16),
              "board file: rc_input's reference_channel is 1-16");

// The blocks in use.
constexpr unsigned kEscTimer = board_config::kEscTimer;  // TIM1, TIM2 or TIM3: the ESCs and the period clock
constexpr unsigned kEscCount = board_config::kEscCount;
// One I2C bus carries the LSM303DLHC (accelerometer and magnetometer in one package) and,
// unless it is on SPI, the L3GD20.
constexpr unsigned kSensorI2c = board_config::kAccelBusNumber;
constexpr bool kGyroOnSpi = board_config::kGyroBusKind == board_config::kBusSpi;
constexpr unsigned kGyroSpi = board_config::kGyroBusNumber;  // SPIn when kGyroOnSpi
constexpr unsigned kLinkUsart = board_config::kLinkUsart;
// The ESC protocol (board file esc_protocol): servo PWM at 400 Hz, or DShot frames the ESC
// timer drives from a DMA burst, one bit an update. With DShot the ESC timer counts bits, so
// the 5 ms period clock is the basic timer TIM7 (RM0091 §21), which no pin needs.
constexpr bool kEscDshot = board_config::kEscProtocol == board_config::kEscDshot;
constexpr uint32_t kEscDshotBitHz = board_config::kEscDshotBitHz;
constexpr unsigned kPeriodTimer = kEscDshot ? 7 : kEscTimer;
static_assert(!kEscDshot || kEscDshotBitHz == 150'000 || kEscDshotBitHz == 300'000 || kEscDshotBitHz == 600'000,
              "board file: DShot150, DShot300 or DShot600");

static_assert(kEscTimer >= 1 && kEscTimer <= 3, "board file: the ESCs need TIM1, TIM2 or TIM3 (4 channels)");
static_assert(kEscCount == 4, "board file: the mixer drives 4 ESCs");
static_assert(board_config::kAccelBusKind == board_config::kBusI2c &&
                  board_config::kMagBusKind == board_config::kBusI2c && board_config::kMagBusNumber == kSensorI2c,
              "board file: the LSM303DLHC (accelerometer and magnetometer) is one I2C device on one bus");
static_assert(kSensorI2c == 1 || kSensorI2c == 2, "board file: the sensors need I2C1 or I2C2");
static_assert(kGyroOnSpi ? kGyroSpi == 1 || kGyroSpi == 2
                         : board_config::kGyroBusKind == board_config::kBusI2c &&
                               board_config::kGyroBusNumber == kSensorI2c,
              "board file: the L3GD20 is on SPI1, SPI2 or the LSM303DLHC's I2C bus");
static_assert(kLinkUsart == 1 || kLinkUsart == 2, "board file: the link needs USART1 or USART2");

// I2C addresses (7-bit).
constexpr uint8_t kGyroAddress7 = board_config::kGyroI2cAddress;  // SDO/SA0 high: 0x6B, low: 0x6A
constexpr uint8_t kAccelAddress7 = board_config::kAccelI2cAddress;
constexpr uint8_t kMagAddress7 = board_config::kMagI2cAddress;
static_assert(kGyroOnSpi || kGyroAddress7 == 0x6A || kGyroAddress7 == 0x6B,
              "board file: the L3GD20 answers at 0x6A or 0x6B (datasheet, I2C operation)");
static_assert(kAccelAddress7 == 0x19 && kMagAddress7 == 0x1E,
              "board file: the LSM303DLHC answers at 0x19 and 0x1E (datasheet, I2C operation)");

// DMA1 channels without the SYSCFG_CFGR1 remaps (RM0091 §10.3.7 table 30, STM32F07x).
// Requests that share a channel are ORed, so only one of them may be enabled. The firmware
// enables these two and no other: the I2C master writes the sub-address on TXIS, not by DMA
// (TXDMAEN = 0), the SPI is polled and the timers request nothing, so I2C1_TX and SPI1_RX on
// channel 2 or I2C2_TX and SPI2_RX on channel 4 never compete with USART1_TX or USART2_TX
// there, and no board needs a remap (USART2 with I2C2, as on the relocated board, included).
// With DShot the ESC timer's update request is a third (TIM1_UP 5, TIM2_UP 2, TIM3_UP 3);
// TIM3_UP shares channel 3 with I2C1_RX, which SYSCFG_CFGR1 I2C1_DMA_RMP then moves to 7.
namespace dma_channel {
constexpr unsigned kLinkTx = kLinkUsart == 1 ? 2 : 4;    // USART1_TX, USART2_TX
constexpr unsigned kEscUpdate = kEscTimer == 1 ? 5 : kEscTimer == 2 ? 2 : 3;  // TIMx_UP
constexpr bool kI2c1Remapped = kEscDshot && kSensorI2c == 1 && kEscUpdate == 3;
constexpr unsigned kSensorRx = kSensorI2c == 1 ? (kI2c1Remapped ? 7 : 3) : 5;  // I2C1_RX, I2C2_RX
static_assert(kLinkTx != kSensorRx, "the link TX and the sensor RX need channels of their own");
static_assert(!kEscDshot || (kEscUpdate != kLinkTx && kEscUpdate != kSensorRx),
              "board file: DShot needs the ESC timer's update DMA channel (TIM1_UP 5, TIM2_UP 2, TIM3_UP 3) "
              "free of the link's TX (USART1 2, USART2 4) and the sensor bus's RX (I2C2 5)");
}  // namespace dma_channel

// IRQ numbers, RM0091 §11.1.3 Table 37 (vector table).
namespace irq {
constexpr unsigned kDma1Ch2_3 = 10;
constexpr unsigned kDma1Ch4_7 = 11;
constexpr unsigned kTim1BrkUpTrgCom = 13;  // TIM1's update shares its line with break, trigger and COM
constexpr unsigned kTim2 = 15;
constexpr unsigned kTim3 = 16;
constexpr unsigned kI2c1 = 23;
constexpr unsigned kI2c2 = 24;
constexpr unsigned kUsart1 = 27;
constexpr unsigned kUsart2 = 28;

// The lines this board's firmware uses.
constexpr unsigned kTim7 = 18;
constexpr unsigned kEscTimer = board::kEscTimer == 1 ? kTim1BrkUpTrgCom : board::kEscTimer == 2 ? kTim2 : kTim3;
constexpr unsigned kPeriodTimer = kEscDshot ? kTim7 : kEscTimer;  // the 5 ms period clock's update
constexpr unsigned kSensorI2c = board::kSensorI2c == 1 ? kI2c1 : kI2c2;
constexpr unsigned kLink = kLinkUsart == 1 ? kUsart1 : kUsart2;
constexpr unsigned kNoLine = 0xFFu;  // a line this board's firmware does not use
constexpr unsigned kRcInput = !kRcSbus ? kNoLine : kRcUsart == 1 ? kUsart1 : kUsart2;
constexpr unsigned kLinkTxDma = dma_channel::kLinkTx <= 3 ? kDma1Ch2_3 : kDma1Ch4_7;
}  // namespace irq

// Pins, from the board file.
constexpr Pin kLinkTx = board_config::kLinkTx;
constexpr Pin kLinkRx = board_config::kLinkRx;
constexpr Pin kRcRx = board_config::kRcRx;
constexpr Pin kSensorI2cScl = kSensorI2c == 1 ? board_config::kI2c1Scl : board_config::kI2c2Scl;
constexpr Pin kSensorI2cSda = kSensorI2c == 1 ? board_config::kI2c1Sda : board_config::kI2c2Sda;
constexpr Pin kGyroSpiSck = kGyroSpi == 1 ? board_config::kSpi1Sck : board_config::kSpi2Sck;
constexpr Pin kGyroSpiMiso = kGyroSpi == 1 ? board_config::kSpi1Miso : board_config::kSpi2Miso;
constexpr Pin kGyroSpiMosi = kGyroSpi == 1 ? board_config::kSpi1Mosi : board_config::kSpi2Mosi;
constexpr Pin kGyroCs = board_config::kGyroCs;  // a GPIO output, low selects
static constexpr const Pin (&kEscPins)[kEscCount] = board_config::kEscPin;  // ESC1 (motor 1) first
constexpr unsigned kLedCount = board_config::kLedCount;
static constexpr const Pin (&kLedPins)[kLedCount ? kLedCount : 1] = board_config::kLedPin;

constexpr bool escs_in_channel_order() {
    for (unsigned esc = 0; esc < kEscCount; ++esc)
        if (board_config::kEscChannel[esc] != esc + 1u) return false;
    return true;
}
// ESCk on CHk, as the boards so far wire them: the period's CCR writes then need no table.
constexpr bool kEscsInChannelOrder = escs_in_channel_order();
// The timer channel (0-based: the CCR index) that drives ESC `esc`.
constexpr unsigned esc_channel_index(unsigned esc) {
    return kEscsInChannelOrder ? esc : board_config::kEscChannel[esc] - 1u;
}

constexpr bool escs_on_distinct_channels() {
    unsigned seen = 0;
    for (unsigned esc = 0; esc < kEscCount; ++esc) {
        const unsigned channel = board_config::kEscChannel[esc];
        if (channel < 1 || channel > 4) return false;
        seen |= 1u << (channel - 1u);
    }
    return seen == 0b1111u;
}
template <typename... Pins>
constexpr bool all_wired(Pins... pins) {
    return ((wired(pins) && valid(pins)) && ...);
}
constexpr bool all_wired_in(const Pin *pins, unsigned n) {
    for (unsigned i = 0; i < n; ++i)
        if (!all_wired(pins[i])) return false;
    return true;
}
static_assert(escs_on_distinct_channels(), "board file: the 4 ESCs on channels 1-4 of their timer, one each");
static_assert(all_wired_in(kEscPins, kEscCount), "board file: an ESC pin is not wired");
static_assert(all_wired(kLinkTx, kLinkRx), "board file: the link's USART pins are not wired");
static_assert(!kRcSbus || all_wired(kRcRx), "board file: the RC receiver's RX pin is not wired");
static_assert(all_wired(kSensorI2cScl, kSensorI2cSda), "board file: the sensor I2C bus's pins are not wired");
static_assert(!kGyroOnSpi || all_wired(kGyroSpiSck, kGyroSpiMiso, kGyroSpiMosi, kGyroCs),
              "board file: the gyro's SPI bus or chip select is not wired");
static_assert(all_wired_in(kLedPins, kLedCount), "board file: an LED pin is not wired");

// GPIO ports with a pin the firmware configures, bit n for port n (their clocks are enabled).
constexpr uint32_t port_bit(Pin pin) { return wired(pin) ? 1u << pin.port : 0u; }
constexpr uint32_t ports_in_use() {
    uint32_t ports = port_bit(kLinkTx) | port_bit(kLinkRx) | port_bit(kSensorI2cScl) | port_bit(kSensorI2cSda);
    if (kRcSbus) ports |= port_bit(kRcRx);
    if (kGyroOnSpi)
        ports |= port_bit(kGyroSpiSck) | port_bit(kGyroSpiMiso) | port_bit(kGyroSpiMosi) | port_bit(kGyroCs);
    for (const Pin &pin : kEscPins) ports |= port_bit(pin);
    for (unsigned i = 0; i < kLedCount; ++i) ports |= port_bit(kLedPins[i]);
    return ports;
}
constexpr uint32_t kPortsInUse = ports_in_use();

// Link pins only (used also when the clock could not be set up).
void configure_link_pins();
// The RC receiver's RX pin (rc_input).
void configure_rc_pin();
// Sensor bus, gyro chip select, ESC PWM and LED pins.
void configure_sensor_and_esc_pins();
// LED `index` (0 = LED 1) on or off; the board has kLedCount of them.
void set_led(unsigned index, bool on);

}  // namespace board
