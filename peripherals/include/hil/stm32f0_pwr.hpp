// SPDX-License-Identifier: MIT
// STM32F0 power control (PWR), RM0091 section 5: PWR_CR and PWR_CSR, the backup domain's
// write protection (DBP), the programmable voltage detector (PVD) on EXTI line 16, the
// low-power mode a deep sleep enters (LPDS, PDDS; 5.3), the wake-up flag WUF with the
// WKUP pins (EWUPx) and the standby flag SBF.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace pwr {
constexpr uint32_t kBase = 0x40007000u;  // RM0091 2.2.2, APB1; clock enable APB1ENR.PWREN (bit 28)
// Register offsets (5.4).
enum Offset : uint32_t { CR = 0x00, CSR = 0x04 };
// PWR_CR (5.4.1), reset 0: CWUF and CSBF clear WUF and SBF and always read 0 (w)
constexpr Field LPDS{0}, PDDS{1}, CWUF{2, 1, Access::w}, CSBF{3, 1, Access::w}, PVDE{4}, PLS{5, 3}, DBP{8};
constexpr Field kCrFields[] = {LPDS, PDDS, CWUF, CSBF, PVDE, PLS, DBP};
constexpr Reg kCr = reg("PWR_CR", CR, kCrFields);
// PWR_CSR (5.4.2): EWUP1..EWUP8 are bits 8..15.
constexpr Field WUF{0}, SBF{1}, PVDO{2}, VREFINTRDY{3}, EWUP{8, 8};
// The PVD thresholds of DS9826 table 23 (PVD characteristics, typical values), V, by PLS.
struct PvdThreshold {
    double rising_v, falling_v;
};
constexpr PvdThreshold kPvdThresholds[8] = {
    {2.18, 2.08}, {2.28, 2.18}, {2.38, 2.28}, {2.48, 2.38}, {2.58, 2.48}, {2.68, 2.58}, {2.78, 2.68}, {2.88, 2.78},
};
constexpr double kDefaultVdd = 3.3;  // V: the board's supply unless a case says otherwise
// The WKUPx pins bonded out on the STM32F072RB's LQFP64 (DS9826 table 13, pin definitions;
// boards/mcu/stm32f072rb.yaml): port (0 = A) and pin by x - 1. WKUP3 (PE6) and WKUP8 (PF2) are
// pins of the 100-pin package only.
struct WkupPin {
    bool bonded;
    unsigned port, pin;
};
constexpr WkupPin kWkupPins[8] = {
    {true, 0, 0}, {true, 2, 13}, {false, 4, 6}, {true, 0, 2}, {true, 2, 5}, {true, 1, 5}, {true, 1, 15}, {false, 5, 2},
};
// What a deep sleep (SLEEPDEEP = 1) enters, RM0091 5.3 table 16.
enum class DeepSleep { stop, stop_low_power_regulator, standby, standby_refused };
}  // namespace pwr

class Stm32f0Pwr : public BusBlock {
public:
    // pvd_output(level, now): the PVD output on EXTI line 16 (RM0091 5.2.3, 11.2.5).
    Stm32f0Pwr(EventSink &sink, std::function<void(bool level, Time now)> pvd_output, double vdd_v = pwr::kDefaultVdd);
    const char *name() const override { return "PWR"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // DBP: the backup domain (RCC_BDCR, the RTC and its backup registers) accepts writes (5.1.4).
    bool backup_writable() const { return pwr::DBP.on(cr_); }
    // The supply VDD, volts (a board or case parameter): the PVD compares it with PLS's threshold.
    void set_vdd(double volts, Time now);
    double vdd_v() const { return vdd_v_; }
    bool pvd_output() const { return pvdo_; }

    // The mode a WFI with SLEEPDEEP enters (5.3.5, 5.3.6, table 16): Stop with PDDS = 0 (its
    // regulator per LPDS), Standby with PDDS = 1 once WUF is clear; with WUF set the Standby
    // entry is refused (reported as the firmware's mistake).
    pwr::DeepSleep deep_sleep(Time now);
    // A wake-up event (5.4.2 WUF: a WKUP pin's rising edge, the RTC's alarm A, wakeup timer,
    // tamper or time-stamp): WUF sets.
    void wakeup_event(Time now);
    // The WKUP pins' levels, bit x - 1 for WKUPx (only the bonded ones move): a rising edge
    // on an enabled pin is a wake-up event; on_wkup_edge(x, now) is told of it.
    void wkup_levels(uint32_t levels, Time now);
    std::function<void(unsigned wkup, Time)> on_wkup_edge;
    // Reset by a wake-up from Standby (a power reset of the core domain, RM0091 6.1.2): PWR_CR
    // resets, PWR_CSR keeps WUF and EWUPx ("not reset by wakeup from Standby mode", 5.4.2),
    // SBF sets.
    void standby_reset(Time now);
    // A power-on reset: WUF and SBF clear too.
    void power_on_reset(Time now);
    bool wuf() const { return wuf_; }
    bool sbf() const { return sbf_; }

private:
    void update_pvd(Time now);

    EventSink &sink_;
    std::function<void(bool, Time)> pvd_output_;
    double vdd_v_;
    uint32_t cr_ = 0, ewup_ = 0;
    uint32_t wkup_levels_ = 0;
    bool pvdo_ = false;
    bool wuf_ = false, sbf_ = false;
};

}  // namespace hil
