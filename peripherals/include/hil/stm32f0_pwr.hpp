// SPDX-License-Identifier: MIT
// STM32F0 power control (PWR), RM0091 section 5: PWR_CR and PWR_CSR, the backup domain's
// write protection (DBP), the programmable voltage detector (PVD) on EXTI line 16.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace pwr {
constexpr uint32_t kBase = 0x40007000u;  // RM0091 2.2.2, APB1; clock enable APB1ENR.PWREN (bit 28)
// Register offsets (5.4).
enum Offset : uint32_t { CR = 0x00, CSR = 0x04 };
// PWR_CR (5.4.1)
constexpr Field LPDS{0}, PDDS{1}, CWUF{2}, CSBF{3}, PVDE{4}, PLS{5, 3}, DBP{8};
constexpr uint32_t kCrWritable = LPDS.mask() | PDDS.mask() | PVDE.mask() | PLS.mask() | DBP.mask();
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

private:
    void update_pvd(Time now);

    EventSink &sink_;
    std::function<void(bool, Time)> pvd_output_;
    double vdd_v_;
    uint32_t cr_ = 0, ewup_ = 0;
    bool pvdo_ = false;
};

}  // namespace hil
