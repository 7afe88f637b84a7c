// SPDX-License-Identifier: MIT
// Pin set-up for the board contract: RM0091 §8.3 (GPIO functional description).
#include "board.hpp"

namespace board {
namespace {

using gpio::Afr;
using gpio::Moder;
using gpio::Ospeedr;
using gpio::Otyper;
using gpio::Pupdr;

struct PinConfig {
    uint32_t output_type;  // Otyper::k*
    uint32_t pull;         // Pupdr::k*
    uint32_t speed;        // Ospeedr::k*
};

// Selects AF1 and the electrical options first, then hands the pin to the
// peripheral by switching MODER last, so the pin never drives a wrong level.
// Read-modify-write keeps the other pins (PA13/PA14 SWD) untouched.
void configure_af1(Pin pin, PinConfig config) {
    auto &port = gpio::regs(pin.port);
    const unsigned afr_index = pin.number / 8u;
    const unsigned afr_slot = pin.number % 8u;
    port.afr[afr_index].modify(Afr::AFSEL::mask(afr_slot), Afr::AFSEL::of(afr_slot, Afr::kAf1));
    port.otyper.modify(Otyper::OT::mask(pin.number), Otyper::OT::of(pin.number, config.output_type));
    port.ospeedr.modify(Ospeedr::OSPEED::mask(pin.number), Ospeedr::OSPEED::of(pin.number, config.speed));
    port.pupdr.modify(Pupdr::PUPD::mask(pin.number), Pupdr::PUPD::of(pin.number, config.pull));
    port.moder.modify(Moder::MODE::mask(pin.number), Moder::MODE::of(pin.number, Moder::kAlternate));
}

}  // namespace

void configure_link_pins() {
    configure_af1(kUsart1Tx, {Otyper::kPushPull, Pupdr::kNone, Ospeedr::kLow});
    // Pull-up keeps an unconnected RX line idle (mark) instead of floating into framing errors.
    configure_af1(kUsart1Rx, {Otyper::kPushPull, Pupdr::kPullUp, Ospeedr::kLow});
}

void configure_sensor_and_esc_pins() {
    // I2C needs open-drain (RM0091 §26.4.1). The internal pull-ups only help a board
    // without external ones; 400 kHz relies on the board's external pull-ups.
    configure_af1(kI2c1Scl, {Otyper::kOpenDrain, Pupdr::kPullUp, Ospeedr::kHigh});
    configure_af1(kI2c1Sda, {Otyper::kOpenDrain, Pupdr::kPullUp, Ospeedr::kHigh});
    // Pull-down holds an ESC input low whenever the timer output is not enabled.
    for (const Pin &pin : kEscPins) configure_af1(pin, {Otyper::kPushPull, Pupdr::kPullDown, Ospeedr::kLow});
}

}  // namespace board
