// SPDX-License-Identifier: MIT
// STM32F0 PWR: the backup domain's write protection (DBP), the PVD with the datasheet's
// rising and falling thresholds, the voltage reference's ready flag, and the wake-up pin
// enables. Stop and Standby need the core to stop: their configuration is reported as
// not modelled. RM0091 section 5 (5.1.4 backup domain access, 5.2.3 PVD, 5.3 low-power
// modes, 5.4 registers).
#include "hil/stm32f0_pwr.hpp"

#include <cstdio>

namespace hil {
using namespace pwr;

Stm32f0Pwr::Stm32f0Pwr(EventSink &sink, std::function<void(bool, Time)> pvd_output, double vdd_v)
    : sink_(sink), pvd_output_(std::move(pvd_output)), vdd_v_(vdd_v) {
    reset(0);
}

// 5.4: PWR_CR and PWR_CSR reset to 0 on a system reset (WUF and SBF only on power-on: the
// bench has no Standby, so they are never set).
void Stm32f0Pwr::reset(Time now) {
    cr_ = 0;
    ewup_ = 0;
    update_pvd(now);
}

void Stm32f0Pwr::set_vdd(double volts, Time now) {
    vdd_v_ = volts;
    update_pvd(now);
}

// 5.2.3: with PVDE set, PVDO is 1 while VDD is below the PLS threshold; the threshold has a
// hysteresis (DS9826 table 23), so VDD must fall below the falling threshold to set PVDO and
// rise above the rising one to clear it. A change of PVDO is an edge on EXTI line 16.
void Stm32f0Pwr::update_pvd(Time now) {
    bool out = false;
    if (PVDE.on(cr_)) {
        const PvdThreshold &th = kPvdThresholds[PLS.get(cr_)];
        out = pvdo_ ? vdd_v_ < th.rising_v : vdd_v_ < th.falling_v;
    }
    if (out == pvdo_) return;
    pvdo_ = out;
    if (pvd_output_) pvd_output_(out, now);
}

uint32_t Stm32f0Pwr::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case CR: return cr_;
    case CSR: {
        uint32_t v = EWUP.put(0, ewup_) | VREFINTRDY.bit();  // 5.4.2: the regulator is up once code runs
        if (pvdo_) v |= PVDO.bit();
        return v;
    }
    default: break;
    }
    sink_.guest_error(now, offset, "PWR read of reserved offset");
    return 0;
}

void Stm32f0Pwr::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    char b[160];
    switch (offset) {
    case CR:
        // 5.3.5, 5.3.6: Stop (LPDS, PDDS = 0) and Standby (PDDS = 1) are entered on WFI with
        // SLEEPDEEP; the bench's core does not stop, so the configuration is the bench's gap.
        if ((LPDS.on(v) && !LPDS.on(cr_)) || (PDDS.on(v) && !PDDS.on(cr_))) {
            std::snprintf(b, sizeof b, "PWR_CR = 0x%08X: %s (Stop/Standby entry on SLEEPDEEP + WFI) not modelled", v,
                          PDDS.on(v) ? "PDDS, Standby" : "LPDS, Stop with the regulator in low-power mode");
            sink_.unmodelled(now, offset, b);
        }
        cr_ = v & kCrWritable;  // CWUF and CSBF read 0; WUF and SBF are never set here
        update_pvd(now);
        return;
    case CSR:
        if (v & ~EWUP.mask()) {
            std::snprintf(b, sizeof b, "PWR_CSR = 0x%08X: WUF, SBF, PVDO, VREFINTRDY are read-only", v);
            sink_.guest_error(now, offset, b);
        }
        ewup_ = EWUP.get(v);
        if (ewup_) sink_.unmodelled(now, offset, "PWR_CSR.EWUPx: the WKUP pins wake from Standby, which is not modelled");
        return;
    default: break;
    }
    sink_.guest_error(now, offset, "PWR write of reserved offset");
}

}  // namespace hil
