// SPDX-License-Identifier: MIT
// Pin set-up from the board file: RM0091 §8.3 (GPIO functional description).
#include "board.hpp"

namespace board {
namespace {

using gpio::Afr;
using gpio::Bsrr;
using gpio::Moder;
using gpio::Ospeedr;
using gpio::Otyper;
using gpio::Pupdr;

struct PinConfig {
    uint32_t output_type;  // Otyper::k*
    uint32_t pull;         // Pupdr::k*
    uint32_t speed;        // Ospeedr::k*
};

// Selects the pin's alternate function (board file) and the electrical options first, then
// hands the pin to the peripheral by switching MODER last, so the pin never drives a wrong
// level. Read-modify-write keeps the other pins (PA13/PA14 SWD) untouched.
void configure_af(Pin pin, PinConfig config) {
    auto &port = gpio::regs(pin.port);
    const unsigned afr_index = pin.pin / 8u;
    const unsigned afr_slot = pin.pin % 8u;
    port.afr[afr_index].modify(Afr::AFSEL::mask(afr_slot), Afr::AFSEL::of(afr_slot, pin.af));
    port.otyper.modify(Otyper::OT::mask(pin.pin), Otyper::OT::of(pin.pin, config.output_type));
    port.ospeedr.modify(Ospeedr::OSPEED::mask(pin.pin), Ospeedr::OSPEED::of(pin.pin, config.speed));
    port.pupdr.modify(Pupdr::PUPD::mask(pin.pin), Pupdr::PUPD::of(pin.pin, config.pull));
    port.moder.modify(Moder::MODE::mask(pin.pin), Moder::MODE::of(pin.pin, Moder::kAlternate));
}

void drive(Pin pin, bool high) { gpio::regs(pin.port).bsrr.write(high ? Bsrr::bs(pin.pin) : Bsrr::br(pin.pin)); }

// A push-pull GPIO output at the reset's low speed, at `high` before MODER makes it an output
// (a chip select never glitches low).
void configure_output(Pin pin, bool high) {
    drive(pin, high);
    gpio::regs(pin.port).moder.modify(Moder::MODE::mask(pin.pin), Moder::MODE::of(pin.pin, Moder::kOutput));
}

}  // namespace

void configure_link_pins() {
    configure_af(kLinkTx, {Otyper::kPushPull, Pupdr::kNone, Ospeedr::kLow});
    // Pull-up keeps an unconnected RX line idle (mark) instead of floating into framing errors.
    configure_af(kLinkRx, {Otyper::kPushPull, Pupdr::kPullUp, Ospeedr::kLow});
}

void configure_rc_pin() {
    // SBUS idles low on the pin (an inverted line): a pull-down keeps an unplugged receiver idle.
    configure_af(kRcRx, {Otyper::kPushPull, Pupdr::kPullDown, Ospeedr::kLow});
}

void configure_sensor_and_esc_pins() {
    // I2C needs open-drain (RM0091 §26.4.1). The internal pull-ups only help a board
    // without external ones; 400 kHz relies on the board's external pull-ups.
    configure_af(kSensorI2cScl, {Otyper::kOpenDrain, Pupdr::kPullUp, Ospeedr::kHigh});
    configure_af(kSensorI2cSda, {Otyper::kOpenDrain, Pupdr::kPullUp, Ospeedr::kHigh});
    if constexpr (kGyroOnSpi) {
        configure_output(kGyroCs, true);  // deselected
        // SCK idles at CPOL = 1 before the SPI drives it (RM0091 §28.5.6: pull-up for CPOL 1);
        // medium speed (up to 10 MHz) carries the 6 MHz clock. MISO is released while CS is high.
        configure_af(kGyroSpiSck, {Otyper::kPushPull, Pupdr::kPullUp, Ospeedr::kMedium});
        configure_af(kGyroSpiMiso, {Otyper::kPushPull, Pupdr::kPullUp, Ospeedr::kMedium});
        configure_af(kGyroSpiMosi, {Otyper::kPushPull, Pupdr::kNone, Ospeedr::kMedium});
    }
    // Pull-down holds an ESC input low whenever the timer output is not enabled.
    for (const Pin &pin : kEscPins) configure_af(pin, {Otyper::kPushPull, Pupdr::kPullDown, Ospeedr::kLow});
    if constexpr (kLedCount > 0)
        for (const Pin &pin : kLedPins) configure_output(pin, false);
}

void set_led(unsigned index, bool on) { drive(kLedPins[index], on); }

}  // namespace board
