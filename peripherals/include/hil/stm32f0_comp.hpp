// SPDX-License-Identifier: MIT
// STM32F0 comparators COMP1 and COMP2 (RM0091 section 15, STM32F051/F07x/F09x), with the
// hysteresis and propagation delays of DS9826's comparator characteristics table. One
// register, COMP_CSR, at offset 0x1C of the SYSCFG + COMP block (RM0091 2.2.2 table 1,
// 15.5.1): SYSCFG hands its accesses here (the block shares SYSCFG's clock enable and reset,
// RCC_APB2ENR.SYSCFGCOMPEN, 6.4.7).
#pragma once
#include <array>
#include <functional>

#include "hil/periph.hpp"

namespace hil {

namespace comp {
constexpr uint32_t kCsrOffset = 0x1C;  // in the SYSCFG + COMP block, RM0091 15.5.1
// COMP_CSR (15.5.1), reset 0: COMP1's fields, then COMP2's the same 16 bits up, except SW1 (COMP1
// only, bit 17 is reserved) and WNDWEN (bit 23, in COMP2's half). All rw but OUT, r, and LOCK,
// rwo (once set, its half is read-only until a system reset: the model keeps that).
constexpr unsigned kComp2Shift = 16;
constexpr Field comp2(Field f) {
    f.shift += kComp2Shift;
    return f;
}
constexpr Field EN{0}, SW1{1}, MODE{2, 2}, INSEL{4, 3}, OUTSEL{8, 3}, POL{11}, HYST{12, 2}, OUT{14, 1, Access::r}, LOCK{15};
constexpr Field WNDWEN{23};
constexpr Field kCsrFields[] = {EN,          SW1,          MODE,         INSEL,         OUTSEL,       POL,
                                HYST,        OUT,          LOCK,         comp2(EN),     comp2(MODE),  comp2(INSEL),
                                WNDWEN,      comp2(OUTSEL), comp2(POL),  comp2(HYST),   comp2(OUT),   comp2(LOCK)};
constexpr Reg kCsr = reg("COMP_CSR", kCsrOffset, kCsrFields);
constexpr auto kHalves = repeat<2>(Field{0, 16});  // COMP1's bits, COMP2's
// What software may write of comparator c's half (OUT is the comparator's own).
constexpr uint32_t writable(unsigned c) { return kHalves[c].mask() & kCsr.defined() & ~kCsr.bits(Access::r); }
// COMPxINSEL, the inverting input (15.3.3, 15.5.1).
enum Insel : uint32_t {
    kQuarterVrefint = 0, kHalfVrefint = 1, kThreeQuarterVrefint = 2, kVrefint = 3,
    kInm4Pa4 = 4,  // PA4, with DAC_OUT1 when the DAC drives it
    kInm5Pa5 = 5,  // PA5, with DAC_OUT2
    kInm6 = 6,     // PA0 (COMP1) or PA2 (COMP2)
    kInselReserved = 7,
};
// COMPxOUTSEL (15.5.1): where the output goes besides EXTI and the COMPx_OUT pins.
enum Outsel : uint32_t {
    kNoOutput = 0, kTim1Bkin = 1, kTim1Ic1 = 2, kTim1OcrefClr = 3, kTim2Ic4 = 4, kTim2OcrefClr = 5, kTim3Ic1 = 6,
    kTim3OcrefClr = 7,
};
// COMPxMODE (15.5.1): the power mode, which sets the speed.
enum Mode : uint32_t { kHighSpeed = 0, kMediumSpeed = 1, kLowPower = 2, kUltraLowPower = 3 };
constexpr unsigned kExtiLine[2] = {21, 22};  // RM0091 11.2.5 (EXTI lines): COMP1 output 21, COMP2 22
// Each comparator's inputs on port A (RM0091 15.3.2, DS9826 table 13): non-inverting PA1/PA3,
// inverting INM6 PA0/PA2; INM4 PA4, INM5 PA5.
constexpr unsigned kInpPin[2] = {1, 3}, kInm6Pin[2] = {0, 2}, kInm4Pin = 4, kInm5Pin = 5;
}  // namespace comp

// What the datasheet gives for this comparator (DS9826, comparator characteristics; typical
// values, VDDA >= 2.7 V). Vhys by COMPxHYST (none, low, medium, high); tD, the propagation
// delay for a 200 mV step with 100 mV overdrive, by COMPxMODE (high speed, medium, low power,
// ultra-low power).
struct CompSilicon {
    std::array<double, 4> hysteresis_v = {0.0, 0.008, 0.015, 0.031};
    std::array<Time, 4> delay = {50, 300, 700, 2'000};
};

// What the comparators' inputs see: a pin of port A (its voltage as the ADC would read it,
// NaN if nothing drives it) and VREFINT.
struct CompInputs {
    std::function<double(unsigned pin, Time)> pin_v;
    std::function<double()> vrefint_v;
};

class Stm32f0Comp {
public:
    // on_output(comp 0/1, level, t): an output changed after polarity, at the time it
    // reaches EXTI, the COMPx_OUT pins and the OUTSEL timer input.
    Stm32f0Comp(EventSink &sink, Scheduler &sched, CompInputs inputs, CompSilicon silicon = {});
    uint32_t read_csr(Time now);
    void write_csr(uint32_t value, Time now);
    // A system reset: every bit to 0, LOCK included (15.5.1: LOCK is cleared only by it).
    void reset(Time now);
    // The SYSCFG + COMP block reset by RCC_APB2RSTR.SYSCFGRST: a locked comparator keeps its
    // half (LOCK "can only be cleared by a system reset").
    void block_reset(Time now);
    // An input may have moved (a DAC output, a GPIOA write, a pin level): compare again now.
    void inputs_changed(Time now);

    bool output(unsigned c) const { return out_[c]; }  // COMPxOUT: after polarity, 0 while disabled
    bool enabled(unsigned c) const { return comp::EN.on(half(c)); }
    comp::Outsel outsel(unsigned c) const { return static_cast<comp::Outsel>(comp::OUTSEL.get(half(c))); }
    // Whether COMP1's SW1 joins PA1 to PA4 (the DAC output reaches COMP1's non-inverting input).
    bool sw1_closed() const { return comp::SW1.on(csr_); }
    // Period at which a comparator with an input on a pin compares again while nothing else
    // tells it the pin moved: an outside source changes in virtual time (the flight battery
    // with each plant step), and is seen within this long.
    static constexpr Time kPinPollPeriod = 100'000;  // 100 us (10 kHz); the plant steps at 1 ms
    std::function<void(unsigned comp, bool level, Time t)> on_output;

private:
    uint32_t half(unsigned c) const { return comp::kHalves[c].get(csr_); }
    double inp_v(unsigned c, Time t) const;
    double inm_v(unsigned c, Time t) const;
    bool uses_pin(unsigned c) const;
    void compare(Time now);  // both comparators at now: schedule their output changes
    void on_event(Time t);
    void schedule(Time now);

    EventSink &sink_;
    Scheduler &sched_;
    CompInputs inputs_;
    CompSilicon silicon_;
    Scheduler::Id event_;
    uint32_t csr_ = comp::kCsr.reset();
    std::array<bool, 2> raw_{};          // the comparator's state before polarity (with hysteresis)
    std::array<bool, 2> out_{};          // what the output shows now (after polarity)
    std::array<bool, 2> pending_out_{};  // the output a decision will show at pending_at_
    std::array<Time, 2> pending_at_{kNever, kNever};
    Time next_poll_ = kNever;
    std::array<uint32_t, 2> warned_{};  // OCREF_CLR reported once per selection
};

}  // namespace hil
