// SPDX-License-Identifier: MIT
// STM32F0 PWR: the backup domain's write protection (DBP), the PVD with the datasheet's
// rising and falling thresholds, the voltage reference's ready flag, the mode a deep sleep
// enters (LPDS, PDDS), the wake-up flag with the WKUP pins and the standby flag. The chip
// (stm32f072.cpp) stops the clocks and wakes the core. RM0091 section 5 (5.1.4 backup domain
// access, 5.2.3 PVD, 5.3 low-power modes, 5.4 registers).
#include "hil/stm32f0_pwr.hpp"

#include <cstdio>

namespace hil {
using namespace pwr;

Stm32f0Pwr::Stm32f0Pwr(EventSink &sink, std::function<void(bool, Time)> pvd_output, double vdd_v)
    : sink_(sink), pvd_output_(std::move(pvd_output)), vdd_v_(vdd_v) {
    reset(0);
}

// 5.4: PWR_CR and PWR_CSR's enables reset to 0 on a system reset; WUF and SBF only on a
// power-on reset (CWUF and CSBF clear them).
void Stm32f0Pwr::reset(Time now) {
    cr_ = kCr.reset();
    ewup_ = 0;
    update_pvd(now);
}

void Stm32f0Pwr::power_on_reset(Time now) {
    reset(now);
    wuf_ = sbf_ = false;
}

void Stm32f0Pwr::standby_reset(Time now) {
    cr_ = kCr.reset();
    sbf_ = true;
    update_pvd(now);
}

DeepSleep Stm32f0Pwr::deep_sleep(Time now) {
    if (!PDDS.on(cr_)) return LPDS.on(cr_) ? DeepSleep::stop_low_power_regulator : DeepSleep::stop;
    if (wuf_) {
        // 5.3.6, table 19 (Standby mode entry): SLEEPDEEP, PDDS, and WUF cleared (CWUF) first.
        sink_.guest_error(now, CSR, "Standby entry (WFI with SLEEPDEEP and PDDS) while PWR_CSR.WUF is set: WUF must be "
                                    "cleared first (RM0091 5.3.6, table 19); the core sleeps as in Sleep mode");
        return DeepSleep::standby_refused;
    }
    return DeepSleep::standby;
}

void Stm32f0Pwr::wakeup_event(Time) { wuf_ = true; }

// 5.3.6: a rising edge on an enabled WKUP pin is a wake-up event.
void Stm32f0Pwr::wkup_levels(uint32_t levels, Time now) {
    const uint32_t rising = levels & ~wkup_levels_ & ewup_;
    wkup_levels_ = levels;
    for (unsigned x = 0; x < 8; ++x) {
        if (!((rising >> x) & 1u)) continue;
        wakeup_event(now);
        if (on_wkup_edge) on_wkup_edge(x + 1, now);
    }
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
    case CR: return kCr.read(cr_);
    case CSR: {
        uint32_t v = EWUP.put(0, ewup_) | VREFINTRDY.bit();  // 5.4.2: the regulator is up once code runs
        if (pvdo_) v |= PVDO.bit();
        if (wuf_) v |= WUF.bit();
        if (sbf_) v |= SBF.bit();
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
        // 5.4.1: CWUF clears WUF (after two system clock cycles: before the core can read it
        // back), CSBF clears SBF; both read 0. LPDS and PDDS choose what a deep sleep enters.
        if (CWUF.on(v)) wuf_ = false;
        if (CSBF.on(v)) sbf_ = false;
        cr_ = kCr.write(cr_, v) & ~(CWUF.bit() | CSBF.bit());  // kept as they read
        update_pvd(now);
        return;
    case CSR:
        // WUF, SBF, PVDO and VREFINTRDY are read-only: writing back what they read (HAL's
        // read-modify-write of EWUPx) changes nothing; writing 1 where one reads 0 expects
        // an effect that never comes.
        if (v & ~EWUP.mask() & ~read(CSR, 4, now)) {
            std::snprintf(b, sizeof b, "PWR_CSR = 0x%08X: WUF, SBF, PVDO, VREFINTRDY are read-only", v);
            sink_.guest_error(now, offset, b);
        }
    {
        const uint32_t enabled = EWUP.get(v) & ~ewup_;
        ewup_ = EWUP.get(v);
        for (unsigned x = 0; x < 8; ++x)
            if (((enabled >> x) & 1u) && !kWkupPins[x].bonded) {
                std::snprintf(b, sizeof b, "PWR_CSR.EWUP%u: WKUP%u has no pin on the LQFP64 package (DS9826 table 13)", x + 1, x + 1);
                sink_.guest_error(now, offset, b);
            }
        // 5.4.2, WUF: "an additional wakeup event is detected if the WKUP pin is enabled when
        // the WKUP pin level is already high".
        if (enabled & wkup_levels_) wakeup_event(now);
        return;
    }
    default: break;
    }
    sink_.guest_error(now, offset, "PWR write of reserved offset");
}

}  // namespace hil
