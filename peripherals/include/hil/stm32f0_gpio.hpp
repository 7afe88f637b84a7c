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
constexpr unsigned kPins = 16;
// The registers (8.4.1-8.4.11), all reset 0 but port A's MODER, OSPEEDR and PUPDR: PA13 (SWDIO)
// and PA14 (SWCLK) are alternate functions, PA13 high speed and pulled up, PA14 pulled down.
constexpr auto kModerFields = repeat<kPins>(Field{0, 2});                  // MODERy[1:0] rw
constexpr auto kModerAFields = repeat<kPins>(Field{0, 2}, 0x28000000u);
constexpr auto kOtyperFields = repeat<kPins>(Field{0});                    // OTy rw
constexpr auto kOspeedrFields = repeat<kPins>(Field{0, 2});                // OSPEEDRy[1:0] rw
constexpr auto kOspeedrAFields = repeat<kPins>(Field{0, 2}, 0x0C000000u);
constexpr auto kPupdrFields = repeat<kPins>(Field{0, 2});                  // PUPDRy[1:0] rw
constexpr auto kPupdrAFields = repeat<kPins>(Field{0, 2}, 0x24000000u);
constexpr auto kIdrFields = repeat<kPins>(Field{0, 1, Access::r});         // IDRy r
constexpr auto kOdrFields = repeat<kPins>(Field{0});                       // ODRy rw
constexpr Field BS{0, 16, Access::w}, BR{16, 16, Access::w};               // BSRR: BSy, BRy w
constexpr Field kBsrrFields[] = {BS, BR};
constexpr Field LCK{0, 16}, LCKK{16}, kLckrFields[] = {LCK, LCKK};         // LCKR: LCKy, LCKK rw
constexpr auto kAfrFields = repeat<kPins / 2>(Field{0, 4});                // AFRL, AFRH: AFSELy[3:0] rw
constexpr Field BRR_BR{0, 16, Access::w}, kBrrFields[] = {BRR_BR};         // BRR: BRy w
constexpr Reg kModer = reg("GPIOx_MODER", MODER, kModerFields), kModerA = reg("GPIOA_MODER", MODER, kModerAFields),
              kOtyper = reg("GPIOx_OTYPER", OTYPER, kOtyperFields),
              kOspeedr = reg("GPIOx_OSPEEDR", OSPEEDR, kOspeedrFields),
              kOspeedrA = reg("GPIOA_OSPEEDR", OSPEEDR, kOspeedrAFields),
              kPupdr = reg("GPIOx_PUPDR", PUPDR, kPupdrFields), kPupdrA = reg("GPIOA_PUPDR", PUPDR, kPupdrAFields),
              kIdr = reg("GPIOx_IDR", IDR, kIdrFields), kOdr = reg("GPIOx_ODR", ODR, kOdrFields),
              kBsrr = reg("GPIOx_BSRR", BSRR, kBsrrFields), kLckr = reg("GPIOx_LCKR", LCKR, kLckrFields),
              kAfrl = reg("GPIOx_AFRL", AFRL, kAfrFields), kAfrh = reg("GPIOx_AFRH", AFRH, kAfrFields),
              kBrr = reg("GPIOx_BRR", BRR, kBrrFields);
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

    gpio::Mode mode(unsigned pin) const { return static_cast<gpio::Mode>(gpio::kModerFields[pin].get(moder_)); }
    unsigned alternate(unsigned pin) const {
        return gpio::kAfrFields[pin % (gpio::kPins / 2)].get(pin < gpio::kPins / 2 ? afrl_ : afrh_);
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
