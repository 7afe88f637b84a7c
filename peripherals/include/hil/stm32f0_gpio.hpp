// SPDX-License-Identifier: MIT
// STM32F0 general-purpose I/O port (GPIOA..GPIOF), RM0091 section 8.
#pragma once
#include <functional>

#include "hil/periph.hpp"

namespace hil {

namespace gpio {
enum Offset : uint32_t {
    MODER = 0x00, OTYPER = 0x04, OSPEEDR = 0x08, PUPDR = 0x0C, IDR = 0x10, ODR = 0x14,
    BSRR = 0x18, LCKR = 0x1C, AFRL = 0x20, AFRH = 0x24, BRR = 0x28,
};
enum Mode : uint32_t { kInput = 0, kOutput = 1, kAlternate = 2, kAnalog = 3 };
enum Pull : uint32_t { kNoPull = 0, kPullUp = 1, kPullDown = 2 };
constexpr Field LCKK{16};
}  // namespace gpio

class Stm32f0Gpio : public BusBlock {
public:
    // port: 'A'..'F'. Reset values differ for port A (SWD pins) and B (RM0091 8.4).
    Stm32f0Gpio(EventSink &sink, char port);
    const char *name() const override { return name_; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;

    gpio::Mode mode(unsigned pin) const { return static_cast<gpio::Mode>((moder_ >> (2 * pin)) & 3u); }
    unsigned alternate(unsigned pin) const {
        return pin < 8 ? (afrl_ >> (4 * pin)) & 0xFu : (afrh_ >> (4 * (pin - 8))) & 0xFu;
    }
    // True when `pin` is routed to alternate function `af`: the only way a peripheral reaches the pin.
    bool routed(unsigned pin, unsigned af) const { return mode(pin) == gpio::kAlternate && alternate(pin) == af; }
    // Level of a pin driven from outside (the bench, a sensor's interrupt line); -1 releases
    // it, and an undriven pin follows its pull.
    void drive(unsigned pin, int level, Time now);
    // What IDR reads: the input buffer of every pin (RM0091 8.3.12: 0 in analog mode).
    uint32_t input_levels() const;
    // The digital level on the pin whatever its mode (what an analog input of it sees when
    // no analog source drives it): the output in output mode, else the external drive, else
    // the pull (none in analog mode); -1 for a floating pin.
    int pin_level(unsigned pin) const;
    // What the port's own output driver puts on the pin: 0 or 1, or -1 where it does not
    // drive it (input, analog, alternate function, an open-drain output at 1: RM0091 8.3.10).
    int output_drive(unsigned pin) const;
    // What the chip drives onto the pin (RM0091 8.3.10-8.3.12): kPinLow or kPinHigh (a GPIO
    // output), kPinUndriven (input, analog, an open-drain output at 1: the outside decides),
    // or kPinAlternate + AF (an alternate function drives it; the peripheral says what).
    unsigned pin_state(unsigned pin) const;
    static constexpr unsigned kPinLow = 0, kPinHigh = 1, kPinUndriven = 2, kPinAlternate = 16;
    // Some pin's input level changed (the EXTI multiplexers listen).
    std::function<void(Time, uint32_t levels)> on_input_change;
    // Some pins' pin_state() changed (bit n: pin n): a bench observer listens.
    std::function<void(Time, uint32_t pins)> on_pin_change;

private:
    void write_reg(uint32_t offset, unsigned size, uint32_t value, Time now);
    void notify(Time now);

    EventSink &sink_;
    char port_;
    char name_[6];
    uint32_t moder_ = 0, otyper_ = 0, ospeedr_ = 0, pupdr_ = 0, odr_ = 0, afrl_ = 0, afrh_ = 0;
    uint32_t lckr_ = 0, lock_seq_ = 0;
    bool locked_ = false;
    int external_[16];
    uint32_t levels_ = 0;  // input_levels() when last notified
    unsigned states_[16];  // pin_state() when last notified
};

}  // namespace hil
