// SPDX-License-Identifier: MIT
// STM32F0 RCC: oscillators with start-up times, PLL, SYSCLK switch, bus
// prescalers, clock enables and reset flags, ready interrupts and the clock
// security system. RM0091 section 6.
#include "hil/stm32f0_rcc.hpp"

#include <algorithm>
#include <cstdio>

namespace hil {
using namespace rcc;

namespace {
constexpr uint64_t kHsiHz = 8'000'000;    // RM0091 6.2.2
constexpr uint64_t kHsi48Hz = 48'000'000; // RM0091 6.2.3
constexpr uint32_t kHsiTrimReset = 16;    // RM0091 6.4.1: HSITRIM reset value
constexpr uint32_t kHsiCalFactory = 0x6A; // any factory calibration byte; read-only
constexpr uint32_t kAhbEnrReset = 0x14;   // SRAMEN | FLITFEN (RM0091 6.4.6)
// Bits of CFGR that software may write (SWS is read-only).
constexpr uint32_t kCfgrWritable = SW.mask() | HPRE.mask() | PPRE.mask() | ADCPRE.mask() | PLLSRC.mask() |
                                   PLLXTPRE.mask() | PLLMUL.mask() | MCO.mask() | MCOPRE.mask() | PLLNODIV.mask();
constexpr uint32_t kPllConfig = PLLSRC.mask() | PLLXTPRE.mask() | PLLMUL.mask();

uint32_t hpre_divider(uint32_t hpre) {
    static const uint32_t div[8] = {2, 4, 8, 16, 64, 128, 256, 512};
    return hpre & 0x8 ? div[hpre & 0x7] : 1;
}
uint32_t ppre_divider(uint32_t ppre) { return ppre & 0x4 ? (2u << (ppre & 0x3)) : 1; }

std::string hex(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}
}  // namespace

Stm32f0Rcc::Stm32f0Rcc(EventSink &sink, Scheduler &sched, std::function<void(Time)> clocks_changed, RccTiming timing)
    : sink_(sink), sched_(sched), clocks_changed_(std::move(clocks_changed)), timing_(timing) {
    switch_event_ = sched_.add([this](Time t) { try_switch(t); });
    ready_event_ = sched_.add([this](Time t) { check_ready(t); });
    reset(0);
    csr_flags_ = PORRSTF.bit() | PINRSTF.bit();
}

void Stm32f0Rcc::reset(Time now) {
    // RM0091 6.4: values after a system reset; CSR flags survive (power-on only).
    hsi_on_ = now - timing_.hsi_startup;  // HSI runs out of reset
    hse_on_ = pll_on_ = hsi48_on_ = hsi14_on_ = kNever;
    cr_bits_ = HSITRIM.put(0, kHsiTrimReset);
    cr2_bits_ = HSI14TRIM.put(0, kHsi14TrimReset);
    cfgr_ = cfgr2_ = cfgr3_ = cir_ = 0;
    ahbenr_ = kAhbEnrReset;
    apb1enr_ = apb2enr_ = ahbrstr_ = apb1rstr_ = apb2rstr_ = 0;
    hse_bypass_ = false;
    css_on_ = false;
    lsi_forced_ = false;  // the reset stops the IWDG, and with it the forcing
    lsion_ = false;       // 6.4.10: RCC_CSR resets to 0x0C000000 on a system reset, LSION 0
    run_lsi(now);
    ready_seen_ = 0;
    sws_ = kHsi;
    stopped_ = false;
    sched_.cancel(switch_event_);
    sched_.cancel(ready_event_);
    update_irq();
}

void Stm32f0Rcc::system_reset(Time now, ResetCause cause) {
    if (rtc_clock_changing) rtc_clock_changing(now);  // the LSI stops; the backup domain keeps the rest
    reset(now);
    // Every internal reset also drives NRST low, so PINRSTF is set too (RM0091 6.1.2).
    switch (cause) {
    case ResetCause::PowerOn: csr_flags_ = PORRSTF.bit() | PINRSTF.bit(); break;
    case ResetCause::Pin: csr_flags_ |= PINRSTF.bit(); break;
    case ResetCause::Software: csr_flags_ |= SFTRSTF.bit() | PINRSTF.bit(); break;
    case ResetCause::Iwdg: csr_flags_ |= IWDGRSTF.bit() | PINRSTF.bit(); break;
    case ResetCause::Wwdg: csr_flags_ |= WWDGRSTF.bit() | PINRSTF.bit(); break;
    case ResetCause::LowPower: csr_flags_ |= LPWRRSTF.bit() | PINRSTF.bit(); break;
    // 6.1.2: leaving Standby is a power reset, which resets the flags to CSR's reset value
    // (6.4.10: 0x0C00 0000, PORRSTF and PINRSTF); the firmware tells it apart by PWR_CSR.SBF.
    case ResetCause::Standby: csr_flags_ = PORRSTF.bit() | PINRSTF.bit(); break;
    }
    clocks_changed_(now);
}

bool Stm32f0Rcc::ready(Source s, Time now) const {
    switch (s) {
    case kHsi: return hsi_on_ != kNever && now >= hsi_on_ + timing_.hsi_startup;
    case kHse:
        return hse_on_ != kNever && now >= hse_on_ + timing_.hse_startup && !(crystal_fails && crystal_fails(now));
    case kPll:  // the PLL locks only on a running input clock
        return pll_on_ != kNever && now >= pll_on_ + timing_.pll_lock && (PLLSRC.get(cfgr_) != 2 || ready(kHse, now)) &&
               !(pll_fails && pll_fails(pll_on_));
    case kHsi48: return hsi48_on_ != kNever && now >= hsi48_on_ + timing_.hsi48_startup;
    }
    return false;
}

uint64_t Stm32f0Rcc::pll_hz() const {
    const uint32_t mul = PLLMUL.get(cfgr_) + 2 > 16 ? 16 : PLLMUL.get(cfgr_) + 2;
    const uint32_t prediv = PREDIV.get(cfgr2_) + 1;
    switch (PLLSRC.get(cfgr_)) {
    case 0: return kHsiHz / 2 * mul;
    case 1: return kHsiHz / prediv * mul;
    case 2: return timing_.hse_hz / prediv * mul;
    default: return kHsi48Hz / prediv * mul;
    }
}

uint64_t Stm32f0Rcc::source_hz(uint32_t sws) const {
    switch (sws) {
    case kHsi: return kHsiHz;
    case kHse: return timing_.hse_hz;
    case kPll: return pll_hz();
    default: return kHsi48Hz;
    }
}

uint64_t Stm32f0Rcc::sysclk_hz() const { return stopped_ ? 0 : source_hz(sws_); }

void Stm32f0Rcc::enter_stop(Time now) {
    if (stopped_) return;
    if (rtc_clock_changing) rtc_clock_changing(now);  // HSE/32 may clock the RTC
    stopped_ = true;
    hsi_on_ = hse_on_ = pll_on_ = hsi48_on_ = hsi14_on_ = kNever;
    sched_.cancel(switch_event_);
    sink_.event(now, "clock", "Stop: HSI, HSE, PLL, HSI14, HSI48 off; SYSCLK stopped");
    clocks_changed_(now);
    check_ready(now);
}

void Stm32f0Rcc::exit_stop(Time now) {
    if (!stopped_) return;
    stopped_ = false;
    hsi_on_ = now - timing_.hsi_startup;  // the wake-up time (DS9826 tWUSTOP) includes the HSI's start-up
    sws_ = kHsi;
    cfgr_ = SW.put(cfgr_, kHsi);
    sink_.event(now, "clock", "Stop exit: SYSCLK source 0 at " + std::to_string(sysclk_hz()) + " Hz");
    clocks_changed_(now);
    check_ready(now);
}
uint64_t Stm32f0Rcc::hclk_hz() const { return sysclk_hz() / hpre_divider(HPRE.get(cfgr_)); }
uint64_t Stm32f0Rcc::pclk_hz() const { return hclk_hz() / ppre_divider(PPRE.get(cfgr_)); }
uint64_t Stm32f0Rcc::timclk_hz() const { return ppre_divider(PPRE.get(cfgr_)) == 1 ? pclk_hz() : 2 * pclk_hz(); }
uint64_t Stm32f0Rcc::i2c1_clk_hz() const { return I2C1SW.on(cfgr3_) ? sysclk_hz() : stopped_ ? 0 : kHsiHz; }
uint64_t Stm32f0Rcc::usart2_clk_hz() const {
    switch (USART2SW.get(cfgr3_)) {  // RM0091 6.4.13: same encoding as USART1SW
    case 0: return pclk_hz();
    case 1: return sysclk_hz();
    case 2: return 32'768;  // LSE
    default: return stopped_ ? 0 : kHsiHz;
    }
}

uint64_t Stm32f0Rcc::adc_clk_hz(uint32_t ckmode) const {
    constexpr uint64_t kHsi14Hz = 14'000'000;
    switch (ckmode) {
    case 0: return !stopped_ && (hsi14_on_ != kNever || !HSI14DIS.on(cr2_bits_)) ? kHsi14Hz : 0;
    case 1: return pclk_hz() / 2;
    case 2: return pclk_hz() / 4;
    default: return 0;  // reserved
    }
}

uint64_t Stm32f0Rcc::usart1_clk_hz() const {
    switch (USART1SW.get(cfgr3_)) {
    case 0: return pclk_hz();
    case 1: return sysclk_hz();
    case 2: return 32'768;  // LSE
    default: return stopped_ ? 0 : kHsiHz;
    }
}

void Stm32f0Rcc::try_switch(Time now) {
    const auto want = static_cast<Source>(SW.get(cfgr_));
    if (want == sws_) return;
    if (ready(want, now)) {
        sws_ = want;
        sink_.event(now, "clock", "SYSCLK source " + std::to_string(want) + " at " + std::to_string(sysclk_hz()) + " Hz");
        clocks_changed_(now);
        return;
    }
    // RM0091 6.2.6: the switch happens once the selected source is ready.
    Time on = want == kHse ? hse_on_ : want == kPll ? pll_on_ : want == kHsi48 ? hsi48_on_ : hsi_on_;
    Time startup = want == kHse ? timing_.hse_startup : want == kPll ? timing_.pll_lock
                                                      : want == kHsi48 ? timing_.hsi48_startup : timing_.hsi_startup;
    Time at = on == kNever ? kNever : on + startup;
    if (at != kNever && want == kPll && PLLSRC.get(cfgr_) == 2) at = std::max(at, ready_at(3));  // and its crystal
    // A source past its start-up and still not ready has failed (a fault): no event that would
    // find it so again at once; the next write to RCC tries the switch anew.
    if (at != kNever && at > now) sched_.at(switch_event_, at);
}

Time Stm32f0Rcc::ready_at(unsigned flag) const {
    const auto at = [](Time on, Time startup) { return on == kNever ? kNever : on + startup; };
    switch (flag) {
    case 0: return at(lsi_on_, timing_.lsi_startup);
    case 2: return at(hsi_on_, timing_.hsi_startup);
    case 3: return at(hse_on_, timing_.hse_startup);
    case 4: return pll_on_ == kNever ? kNever : std::max(at(pll_on_, timing_.pll_lock), PLLSRC.get(cfgr_) == 2 ? at(hse_on_, timing_.hse_startup) : 0);
    case 5: return at(hsi14_on_, timing_.hsi14_startup);
    case 6: return at(hsi48_on_, timing_.hsi48_startup);
    case 1: return lse_on_ == kNever || !timing_.lse_crystal ? kNever : at(lse_on_, lse_startup());
    }
    return kNever;
}

Time Stm32f0Rcc::lse_startup() const { return LSEBYP.on(bdcr_) ? 0 : timing_.lse_startup; }

// 6.2.8: RTCSEL picks LSE, LSI or HSE divided by 32; RTCEN gates it. An oscillator clocks the
// RTC from its ready time on.
Stm32f0Rcc::RtcClock Stm32f0Rcc::rtc_clock() const {
    if (!RTCEN.on(bdcr_)) return {0, kNever};
    switch (RTCSEL.get(bdcr_)) {
    case kRtcLse: {
        const Time at = ready_at(1);
        return at == kNever ? RtcClock{0, kNever} : RtcClock{kLseHz, at};
    }
    case kRtcLsi: {
        const Time at = ready_at(0);
        return at == kNever ? RtcClock{0, kNever} : RtcClock{kLsiHz, at};
    }
    case kRtcHseDiv32: {
        const Time at = ready_at(3);
        return at == kNever ? RtcClock{0, kNever} : RtcClock{timing_.hse_hz / 32, at};
    }
    default: return {0, kNever};
    }
}

// 6.2.13: MCO outputs the selected clock divided by 2^MCOPRE (the PLL's halved unless PLLNODIV);
// an oscillator's clock from its ready time on (the CIR flag numbers of ready_at). HSI14 counts
// as running once HSI14RDY is set (HSI14ON); the ADC's own request for it is not a clock at MCO.
Stm32f0Rcc::McoClock Stm32f0Rcc::mco_clock(Time now) const {
    const auto from = [now](Time at, uint64_t hz) -> McoClock {
        if (at == kNever) return {0, kNever};
        return now >= at ? McoClock{hz, kNever} : McoClock{0, at};
    };
    McoClock c{0, kNever};
    switch (MCO.get(cfgr_)) {
    case kMcoHsi14: c = from(ready_at(5), 14'000'000); break;
    case kMcoLsi: c = from(ready_at(0), kLsiHz); break;
    case kMcoLse: c = from(ready_at(1), kLseHz); break;
    case kMcoSysclk: c = {sysclk_hz(), kNever}; break;
    case kMcoHsi: c = from(ready_at(2), kHsiHz); break;
    case kMcoHse:
        c = from(ready_at(3), timing_.hse_hz);
        if (c.hz && !ready(kHse, now)) c = {0, kNever};  // a failed crystal gives no clock
        break;
    case kMcoPll:
        c = from(ready_at(4), PLLNODIV.on(cfgr_) ? pll_hz() : pll_hz() / 2);
        if (c.hz && !ready(kPll, now)) c = {0, kNever};
        break;
    case kMcoHsi48: c = from(ready_at(6), kHsi48Hz); break;
    default: break;  // none, or reserved
    }
    c.hz >>= MCOPRE.get(cfgr_);
    return c;
}

// RM0091 6.4.3: a ready flag is set when its oscillator becomes stable while its enable is
// set. Only enabled flags are watched, so firmware that polls the RDY bits costs no events.
void Stm32f0Rcc::check_ready(Time now) {
    static const Source kReadySource[7] = {kHsi, kHsi, kHsi, kHse, kPll, kHsi, kHsi48};
    Time next = kNever;
    for (unsigned f = 0; f < 7; ++f) {
        const uint32_t bit = 1u << f;
        const Time at = ready_at(f);
        if (at == kNever) { ready_seen_ &= ~bit; continue; }  // off: the next start-up counts again
        if (ready_seen_ & bit) continue;
        const bool stable = now >= at && (f == 0 || f == 1 || f == 2 || f == 5 || ready(kReadySource[f], now));
        if (stable) {
            ready_seen_ |= bit;
            if (cir_ & (bit << kCirEnableShift)) cir_ |= bit;
        } else if ((cir_ & (bit << kCirEnableShift)) && at > now) {
            next = std::min(next, at);
        }
    }
    if (next == kNever) sched_.cancel(ready_event_);
    else sched_.at(ready_event_, next);
    update_irq();
}

void Stm32f0Rcc::run_lsi(Time now) {
    const bool on = lsion_ || lsi_forced_;
    if (on && lsi_on_ == kNever) lsi_on_ = now;
    if (!on) lsi_on_ = kNever;
}

// RM0091 6.2 (watchdog clock): a started IWDG forces the LSI on, and LSIRDY follows after the
// oscillator's start-up time tsu(LSI) as it does for LSION (datasheet DS9826, LSI oscillator
// characteristics: 85 us). LSION reads 1 while the LSI is forced: it cannot be cleared.
void Stm32f0Rcc::force_lsi_on(Time now) {
    lsi_forced_ = true;
    run_lsi(now);
    check_ready(now);
}

void Stm32f0Rcc::update_irq() {
    const bool level = (cir_ & kCirReadyFlags & (cir_ >> kCirEnableShift)) != 0;
    if (level != irq_level_) {
        irq_level_ = level;
        if (irq) irq(level);
    }
    const bool nmi_level = CSSF.on(cir_);
    if (nmi_level != nmi_level_) {
        nmi_level_ = nmi_level;
        if (nmi) nmi(nmi_level);
    }
}

void Stm32f0Rcc::crystal_stopped(Time now) {
    if (hse_on_ == kNever || now < hse_on_ + timing_.hse_startup) return;  // it was not running
    const bool pll_on_hse = pll_on_ != kNever && PLLSRC.get(cfgr_) == 2;
    const bool sysclk_on_hse = sws_ == kHse || (sws_ == kPll && pll_on_hse);
    if (!css_on_) {
        if (sysclk_on_hse)
            sink_.unmodelled(now, CR, "HSE stopped with CSSON=0 while it clocks SYSCLK: the chip would have no clock; "
                                       "a stopped core is not modelled and it runs on");
        return;
    }
    // RM0091 6.2.7: HSE (and a PLL fed by it) switched off, SYSCLK on HSI, CSSF and the NMI.
    sink_.event(now, "clock", "clock security system: HSE failed, SYSCLK to HSI, CSSF set");
    hse_on_ = kNever;  // CSSON stays set; the detector rearms when HSE is ready again
    if (pll_on_hse) pll_on_ = kNever;
    if (sysclk_on_hse) {
        sws_ = kHsi;
        cfgr_ = SW.put(cfgr_, kHsi);
        clocks_changed_(now);
    }
    cir_ |= CSSF.bit();
    check_ready(now);
}

// 6.4.9: the backup domain control register is write-protected unless PWR_CR.DBP is set
// (5.1.4); RTCSEL, once set, changes only after a backup domain reset; LSEBYP is written only
// while the LSE is off; BDRST resets the whole backup domain (6.1.3).
void Stm32f0Rcc::write_bdcr(uint32_t v, Time now) {
    if (!backup_writable || !backup_writable()) {
        sink_.guest_error(now, BDCR, "RCC_BDCR written with PWR_CR.DBP = 0 (backup domain write-protected, RM0091 5.1.4); ignored: " + hex(v));
        return;
    }
    if (rtc_clock_changing) rtc_clock_changing(now);
    if (BDRST.on(v)) {
        bdcr_ = BDRST.bit();
        lse_on_ = kNever;
        if (on_backup_reset) on_backup_reset(now);
        check_ready(now);
        return;
    }
    uint32_t next = v & kBdcrWritable;
    if (RTCSEL.get(bdcr_) != kRtcNone && RTCSEL.get(next) != RTCSEL.get(bdcr_)) {
        sink_.guest_error(now, BDCR, "RCC_BDCR.RTCSEL changed without a backup domain reset (RM0091 6.4.9); kept");
        next = RTCSEL.put(next, RTCSEL.get(bdcr_));
    }
    if (lse_on_ != kNever && LSEBYP.on(next) != LSEBYP.on(bdcr_)) {
        sink_.guest_error(now, BDCR, "RCC_BDCR.LSEBYP written while LSEON = 1 (RM0091 6.4.9); kept");
        next = LSEBYP.put(next, LSEBYP.get(bdcr_));
    }
    bdcr_ = next;
    if (LSEON.on(next) && lse_on_ == kNever) lse_on_ = now;
    if (!LSEON.on(next)) lse_on_ = kNever;
    check_ready(now);
}

// The registers hold between writes, but a ready flag rises at its oscillator's start-up end
// without an event (check_ready() watches only enabled interrupts): until the next one.
bool Stm32f0Rcc::read_is_stable(uint32_t offset, Time now, Time &until) {
    switch (offset) {
    case CR: case CFGR: case CIR: case APB2RSTR: case APB1RSTR: case AHBENR: case APB2ENR: case APB1ENR: case BDCR:
    case CSR: case AHBRSTR: case CFGR2: case CFGR3: case CR2:
        for (unsigned f = 0; f < 7; ++f) {
            const Time at = ready_at(f);
            if (at != kNever && at > now) until = std::min(until, at);
        }
        return true;  // crystal_fails (a case's fault) changes only at the fault's scheduled start and end
    default: return false;
    }
}

uint32_t Stm32f0Rcc::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case CR: {
        uint32_t v = cr_bits_ | HSICAL.put(0, kHsiCalFactory);
        if (hsi_on_ != kNever) v |= HSION.bit();
        if (ready(kHsi, now)) v |= HSIRDY.bit();
        if (hse_on_ != kNever) v |= HSEON.bit();
        if (ready(kHse, now)) v |= HSERDY.bit();
        if (hse_bypass_) v |= HSEBYP.bit();
        if (pll_on_ != kNever) v |= PLLON.bit();
        if (ready(kPll, now)) v |= PLLRDY.bit();
        if (css_on_) v |= CSSON.bit();
        return v;
    }
    case CFGR: return SWS.put(cfgr_, sws_);
    case CIR: check_ready(now); return cir_;
    case APB2RSTR: return apb2rstr_;
    case APB1RSTR: return apb1rstr_;
    case AHBENR: return ahbenr_;
    case APB2ENR: return apb2enr_;
    case APB1ENR: return apb1enr_;
    case BDCR: {
        uint32_t v = bdcr_;
        const Time at = ready_at(1);
        if (at != kNever && now >= at) v |= LSERDY.bit();
        return v;
    }
    case CSR: {
        uint32_t v = csr_flags_;
        if (lsi_on_ != kNever) v |= LSION.bit();
        if (lsi_on_ != kNever && now >= lsi_on_ + timing_.lsi_startup) v |= LSIRDY.bit();
        return v;
    }
    case AHBRSTR: return ahbrstr_;
    case CFGR2: return cfgr2_;
    case CFGR3: return cfgr3_;
    case CR2: {
        uint32_t v = cr2_bits_;
        if (hsi14_on_ != kNever) v |= HSI14ON.bit();
        if (hsi14_on_ != kNever && now >= hsi14_on_ + timing_.hsi14_startup) v |= HSI14RDY.bit();
        if (hsi48_on_ != kNever) v |= HSI48ON.bit();
        if (ready(kHsi48, now)) v |= HSI48RDY.bit();
        return v;
    }
    }
    sink_.guest_error(now, offset, "RCC read of reserved offset");
    return 0;
}

void Stm32f0Rcc::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    const auto pll_uses = [&](uint32_t src) { return PLLSRC.get(cfgr_) == src || (src == 0 && PLLSRC.get(cfgr_) == 1); };
    const auto switch_osc = [&](Time &on, bool want, bool in_use, const char *what) {
        if (want && on == kNever) on = now;
        if (!want && on != kNever) {
            // RM0091 6.4.1, 6.4.13: an oscillator's ON bit cannot be cleared while it clocks SYSCLK or the PLL.
            if (in_use) sink_.guest_error(now, offset, std::string(what) + " cannot be stopped while it clocks SYSCLK or the PLL");
            else on = kNever;
        }
    };
    switch (offset) {
    case CR: {
        if (rtc_clock_changing) rtc_clock_changing(now);  // HSE/32 may clock the RTC
        cr_bits_ = HSITRIM.put(cr_bits_, HSITRIM.get(v));
        const bool pll_running = pll_on_ != kNever;
        switch_osc(hsi_on_, HSION.on(v), sws_ == kHsi || (pll_running && pll_uses(0)), "HSI");
        if (hse_on_ == kNever) hse_bypass_ = HSEBYP.on(v);  // RM0091 6.4.1: HSEBYP is written only while HSE is off
        switch_osc(hse_on_, HSEON.on(v), sws_ == kHse || (pll_running && PLLSRC.get(cfgr_) == 2), "HSE");
        switch_osc(pll_on_, PLLON.on(v), sws_ == kPll, "PLL");
        css_on_ = CSSON.on(v);
        try_switch(now);
        check_ready(now);
        return;
    }
    case CFGR: {
        uint32_t next = (cfgr_ & ~kCfgrWritable) | (v & kCfgrWritable);
        if (pll_on_ != kNever && ((next ^ cfgr_) & kPllConfig)) {
            // RM0091 6.4.2: PLLMUL, PLLSRC, PLLXTPRE are written only while the PLL is off.
            sink_.guest_error(now, offset, "RCC_CFGR PLL configuration written while PLLON=1; ignored");
            next = (next & ~kPllConfig) | (cfgr_ & kPllConfig);
        }
        const bool bus_changed = ((next ^ cfgr_) & (HPRE.mask() | PPRE.mask())) != 0;
        cfgr_ = next;
        if (bus_changed) clocks_changed_(now);
        try_switch(now);
        return;
    }
    case CIR: {
        check_ready(now);
        const uint32_t enables = kCirReadyFlags << kCirEnableShift;
        cir_ = (cir_ & ~enables) | (v & enables);
        cir_ &= ~((v >> kCirClearShift) & (kCirReadyFlags | CSSF.bit()));  // LSIRDYC..CSSC (write 1 to clear)
        update_irq();
        check_ready(now);
        return;
    }
    case APB2RSTR:
    case APB1RSTR:
    case AHBRSTR: {
        uint32_t &reg = offset == APB2RSTR ? apb2rstr_ : offset == APB1RSTR ? apb1rstr_ : ahbrstr_;
        const uint32_t rising = v & ~reg;
        reg = v;
        for (unsigned b = 0; b < 32; ++b)
            if (((rising >> b) & 1u) && on_peripheral_reset) on_peripheral_reset(offset, b, now);
        return;
    }
    case AHBENR: ahbenr_ = v; return;
    case APB2ENR: apb2enr_ = v; return;
    case APB1ENR: apb1enr_ = v; return;
    case BDCR: write_bdcr(v, now); return;
    case CSR:
        if (rtc_clock_changing) rtc_clock_changing(now);
        if (RMVF.on(v)) csr_flags_ = 0;  // RM0091 6.4.10: RMVF clears the reset flags
        lsion_ = LSION.on(v);  // clearing it does not stop an LSI the IWDG forces on
        run_lsi(now);
        check_ready(now);
        return;
    case CFGR2:
        if (pll_on_ != kNever && PREDIV.get(v) != PREDIV.get(cfgr2_)) {  // RM0091 6.4.12: only with the PLL off
            sink_.guest_error(now, offset, "RCC_CFGR2.PREDIV written while PLLON=1; ignored");
            return;
        }
        cfgr2_ = v & PREDIV.mask();
        return;
    case CFGR3: cfgr3_ = v & (USART1SW.mask() | I2C1SW.mask() | CECSW.mask() | USBSW.mask() | ADCSW.mask() | USART2SW.mask()); return;
    case CR2: {
        if (HSI14ON.on(v) && hsi14_on_ == kNever) hsi14_on_ = now;
        if (!HSI14ON.on(v)) hsi14_on_ = kNever;
        cr2_bits_ = v & (HSI14DIS.mask() | HSI14TRIM.mask());
        switch_osc(hsi48_on_, HSI48ON.on(v), sws_ == kHsi48 || (pll_on_ != kNever && PLLSRC.get(cfgr_) == 3), "HSI48");
        try_switch(now);
        check_ready(now);
        return;
    }
    }
    sink_.guest_error(now, offset, "RCC write of reserved offset: " + hex(v));
}

}  // namespace hil
