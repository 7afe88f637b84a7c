// SPDX-License-Identifier: MIT
// STM32F0 RTC: the calendar counted arithmetically in virtual time from RTCCLK through the
// asynchronous and synchronous prescalers (ck_apre, ck_spre; no per-tick events), BCD time
// and date with the 12/24-hour format, leap years and month lengths of 2000-2099, init mode
// (INIT, INITF), write protection (RTC_WPR keys), the shadow registers (RSF, BYPSHAD, the
// lock on a read of SSR or TR until DR is read), the daylight-saving hour steps, alarm A with
// its masks on EXTI line 17, the wakeup timer on EXTI line 20, and the backup registers.
// Every write needs PWR_CR.DBP (RM0091 5.1.4). RM0091 section 22 (22.3 functional
// description, 22.5 interrupts, 22.7 registers).
#include "hil/stm32f0_rtc.hpp"

#include <algorithm>
#include <cstdio>

namespace hil {
using namespace rtc;

namespace {
constexpr uint64_t kDay = 86'400;
// 2000-2099: every fourth year is a leap year (22.3.4: "leap year correction": the RTC
// treats a year divisible by 4 as leap, which is right for 2000-2099).
constexpr uint64_t kCenturyDays = 36'525;
constexpr uint64_t kCentury = kCenturyDays * kDay;

bool leap(unsigned year) { return year % 4 == 0; }
unsigned month_days(unsigned year, unsigned month) {
    static const unsigned days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return month == 2 && leap(year) ? 29 : days[month - 1];
}
struct Date {
    unsigned year, month, day;  // year 0-99 (20yy), month 1-12, day 1-31
};
Date date_of(uint64_t days) {
    days %= kCenturyDays;
    Date d{0, 1, 1};
    while (days >= (leap(d.year) ? 366u : 365u)) days -= leap(d.year) ? 366u : 365u, ++d.year;
    while (days >= month_days(d.year, d.month)) days -= month_days(d.year, d.month), ++d.month;
    d.day = static_cast<unsigned>(days) + 1;
    return d;
}
uint64_t days_of(const Date &d) {
    uint64_t n = 0;
    for (unsigned y = 0; y < d.year; ++y) n += leap(y) ? 366 : 365;
    for (unsigned m = 1; m < d.month && m <= 12; ++m) n += month_days(d.year, m);
    return n + (d.day ? d.day - 1 : 0);
}
unsigned bcd(uint32_t reg, Field tens, Field units) { return tens.get(reg) * 10 + units.get(reg); }
uint32_t put_bcd(uint32_t reg, Field tens, Field units, unsigned v) { return units.put(tens.put(reg, v / 10), v % 10); }
std::string hex(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}
}  // namespace

Stm32f0Rtc::Stm32f0Rtc(EventSink &sink, Scheduler &sched, std::function<Clock()> clock, std::function<bool()> writable,
                       std::function<void(unsigned, bool, Time)> exti)
    : sink_(sink), sched_(sched), clock_(std::move(clock)), writable_(std::move(writable)), exti_(std::move(exti)) {
    event_ = sched_.add([this](Time t) { on_event(t); });
    reset(0);
}

// 22.7: the reset values of a backup domain reset; the backup registers clear (22.7.17, backup
// registers: "reset when a tamper event occurs or by a backup domain reset").
void Stm32f0Rtc::reset(Time now) {
    cr_ = kCr.reset();
    isr_flags_ = 0;  // the flags software clears; the rest of RTC_ISR follows the state
    prer_ = kPrer.reset();
    wutr_ = kWutr.reset();
    alrmar_ = kAlrmar.reset();
    alrmassr_ = kAlrmassr.reset();
    calr_ = kCalr.reset();
    tafcr_ = kTafcr.reset();
    for (auto &b : bkp_) b = kBkp.reset();
    inits_ = false;
    init_at_ = kNever;
    rsf_clear_at_ = now;
    wpr_state_ = 0;
    shadow_locked_ = false;
    frozen_ = false;
    wut_start_ = kNever;
    wut_fired_ = 0;
    const Clock c = clock_ ? clock_() : Clock{0, kNever};
    clock_hz_ = c.hz;
    clock_since_ = c.since;
    anchor(now, Calendar{days_of({0, 1, 1}) * kDay, 1, PREDIV_S.get(prer_)});
    schedule(now);
}

void Stm32f0Rtc::anchor(Time start, const Calendar &c) {
    t0_ = start;
    cal_ = c;
    cal_.seconds %= kCentury;
}

// RTCCLK changed since the anchor (the RCC's clock_changing settled the calendar at change_at_):
// the new clock counts from then, or from its oscillator's ready time if later.
void Stm32f0Rtc::sync_clock() {
    const Clock c = clock_ ? clock_() : Clock{0, kNever};
    if (c.hz == clock_hz_ && c.since == clock_since_) return;
    clock_hz_ = c.hz;
    clock_since_ = c.since;
    t0_ = std::max(t0_, change_at_);
}

void Stm32f0Rtc::clock_changing(Time now) {
    sync_clock();
    settle(now);
    change_at_ = now;
}

void Stm32f0Rtc::system_reset(Time now) {
    rsf_clear_at_ = now;
    shadow_locked_ = false;
    wpr_state_ = 0;
    clock_changed(now);
}

void Stm32f0Rtc::clock_changed(Time now) {
    sync_clock();
    schedule(now);
}

Time Stm32f0Rtc::start() const { return clock_since_ == kNever ? kNever : std::max(t0_, clock_since_); }

// 22.3.3 (clock and prescalers): ck_apre = RTCCLK / (PREDIV_A + 1), ck_spre = ck_apre / (PREDIV_S + 1).
uint64_t Stm32f0Rtc::apre_ticks(Time now) const {
    if (frozen_ || clock_hz_ == 0) return 0;
    const Time s = start();
    if (s == kNever || now <= s) return 0;
    const unsigned __int128 cycles = static_cast<unsigned __int128>(now - s) * clock_hz_ / kNsPerS;
    return static_cast<uint64_t>(cycles / (PREDIV_A.get(prer_) + 1u));
}

Time Stm32f0Rtc::tick_time(uint64_t k) const {
    const unsigned __int128 ns = static_cast<unsigned __int128>(k) * (PREDIV_A.get(prer_) + 1u) * kNsPerS;
    return start() + static_cast<Time>((ns + clock_hz_ - 1) / clock_hz_);
}

// The synchronous prescaler counts SSR down from PREDIV_S at ck_apre; the tick that reloads it
// is ck_spre, which advances the calendar by one second (22.3.3, 22.7.10).
Time Stm32f0Rtc::second_time(uint64_t j) const {
    return tick_time(cal_.ssr + 1 + (j - 1) * (PREDIV_S.get(prer_) + 1ull));
}

Stm32f0Rtc::Calendar Stm32f0Rtc::at(Time now) const {
    const uint64_t n = apre_ticks(now);
    const uint64_t period = PREDIV_S.get(prer_) + 1ull;
    Calendar c = cal_;
    if (n == 0) return c;
    uint64_t secs = 0;
    if (n <= cal_.ssr) {
        c.ssr = static_cast<uint32_t>(cal_.ssr - n);
    } else {
        secs = 1 + (n - cal_.ssr - 1) / period;
        c.ssr = static_cast<uint32_t>(period - 1 - (n - cal_.ssr - 1) % period);
    }
    const uint64_t days = (cal_.seconds + secs) / kDay - cal_.seconds / kDay;
    c.seconds = (cal_.seconds + secs) % kCentury;
    if (c.weekday) c.weekday = static_cast<uint32_t>((cal_.weekday - 1 + days) % 7 + 1);
    return c;
}

// Re-anchor at the last ck_apre tick before now, so the prescaler's phase carries on.
void Stm32f0Rtc::settle(Time now) {
    const uint64_t n = apre_ticks(now);
    if (n == 0) return;
    const Time t = tick_time(n);
    const Calendar c = at(now);
    anchor(t, c);
}

uint32_t Stm32f0Rtc::tr_of(const Calendar &c) const {
    const unsigned sod = static_cast<unsigned>(c.seconds % kDay);
    unsigned h = sod / 3600;
    uint32_t v = 0;
    if (FMT.on(cr_)) {  // 22.7.1: 12-hour format, hours 1-12 and PM
        if (h >= 12) v |= PM.bit();
        h = h % 12 == 0 ? 12 : h % 12;
    }
    v = put_bcd(v, HT, HU, h);
    v = put_bcd(v, MNT, MNU, sod / 60 % 60);
    return put_bcd(v, ST, SU, sod % 60);
}

uint32_t Stm32f0Rtc::dr_of(const Calendar &c) const {
    const Date d = date_of(c.seconds / kDay);
    uint32_t v = WDU.put(0, c.weekday);
    v = put_bcd(v, YT, YU, d.year);
    v = put_bcd(v, MT, MU, d.month);
    return put_bcd(v, DT, DU, d.day);
}

// The hour of a time register (TR or ALRMAR) in 24-hour terms: with FMT the register holds
// 1-12 and PM (22.7.1).
static unsigned hour24(uint32_t reg, bool fmt12) {
    const unsigned h = bcd(reg, HT, HU);
    return fmt12 ? h % 12 + (PM.on(reg) ? 12 : 0) : h;
}

uint32_t Stm32f0Rtc::isr_read(Time now) const {
    uint32_t v = isr_flags_;
    if (!ALRAE.on(cr_) || frozen_) v |= ALRAWF.bit();  // 22.7.4: alarm A may be written
    if (!WUTE.on(cr_) || frozen_) v |= WUTWF.bit();
    if (inits_) v |= INITS.bit();
    const Time two = clock_hz_ ? cycles_to_ns(2, clock_hz_) : kNever;
    if (frozen_) {
        v |= INIT.bit();
        // 22.3.7: INITF follows INIT once the clock domains have synchronised, about 2 RTCCLK cycles.
        const Time s = std::max(init_at_, clock_since_);
        if (clock_hz_ && s != kNever && now >= s + two) v |= INITF.bit();
    } else {
        // 22.3.8: RSF is set each time the calendar is copied to the shadow registers, every
        // 2 RTCCLK cycles; it reads 0 in init mode and after software clears it until the next copy.
        const Time s = std::max(rsf_clear_at_, clock_since_);
        if (clock_hz_ && s != kNever && now >= s + two) v |= RSF.bit();
    }
    return v;
}

uint32_t Stm32f0Rtc::peek(uint32_t offset, Time now) {
    switch (offset) {
    case TR: return shadow_locked_ ? shadow_tr_ : tr_of(at(now));
    case DR: return shadow_locked_ ? shadow_dr_ : dr_of(at(now));
    case SSR: return at(now).ssr;
    default: return read(offset, 4, now);
    }
}

uint32_t Stm32f0Rtc::read(uint32_t offset, unsigned, Time now) {
    sync_clock();
    const bool shadows = !BYPSHAD.on(cr_);
    switch (offset) {
    case TR:
    case SSR:
    case DR: {
        const Calendar c = at(now);
        if (!shadows) return offset == TR ? tr_of(c) : offset == DR ? dr_of(c) : c.ssr;
        // 22.3.8: a read of SSR or TR freezes the higher-order shadow registers until DR is read.
        if (offset == DR) {
            const uint32_t v = shadow_locked_ ? shadow_dr_ : dr_of(c);
            shadow_locked_ = false;
            return v;
        }
        if (!shadow_locked_) {
            shadow_tr_ = tr_of(c);
            shadow_dr_ = dr_of(c);
            shadow_locked_ = true;
        }
        return offset == TR ? shadow_tr_ : c.ssr;
    }
    case CR: return kCr.read(cr_);
    case ISR: return kIsr.read(isr_read(now));
    case PRER: return kPrer.read(prer_);
    case WUTR: return kWutr.read(wutr_);
    case ALRMAR: return kAlrmar.read(alrmar_);
    case WPR: return kWpr.read(0);  // write-only: reads 0 (22.7.8)
    case SHIFTR: return kShiftr.read(0);
    // No timestamp is ever taken (TSE is reported as not modelled).
    case TSTR: return kTstr.read(0);
    case TSDR: return kTsdr.read(0);
    case TSSSR: return kTsssr.read(0);
    case CALR: return kCalr.read(calr_);
    case TAFCR: return kTafcr.read(tafcr_);
    case ALRMASSR: return kAlrmassr.read(alrmassr_);
    default: break;
    }
    if (offset >= BKP0R && offset < BKP0R + 4 * kBackupRegisters) return kBkp.read(bkp_[(offset - BKP0R) / 4]);
    sink_.guest_error(now, offset, "RTC read of reserved offset");
    return 0;
}

// 22.3.7 (RTC register write protection): after a backup domain reset every register but
// RTC_ISR[13:8], RTC_TAFCR and RTC_BKPxR is write-protected until 0xCA then 0x53 are written
// to RTC_WPR; any other key locks it again.
bool Stm32f0Rtc::write_protected(uint32_t offset, Time now) {
    if (wpr_state_ == 2) return false;
    sink_.guest_error(now, offset, "RTC register written while write-protected (RTC_WPR keys 0xCA, 0x53 not written, RM0091 22.3.7); ignored");
    return true;
}

void Stm32f0Rtc::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    sync_clock();
    if (!writable_ || !writable_()) {  // RM0091 5.1.4: the backup domain is write-protected
        sink_.guest_error(now, offset, "RTC written with PWR_CR.DBP = 0 (backup domain write-protected, RM0091 5.1.4); ignored: " + hex(v));
        return;
    }
    const bool initf = (isr_read(now) & INITF.bit()) != 0;
    switch (offset) {
    case WPR:
        wpr_state_ = KEY.get(v) == kKey1 ? 1 : (wpr_state_ == 1 && KEY.get(v) == kKey2) ? 2 : 0;
        return;
    case TR:
    case DR: {
        if (write_protected(offset, now)) return;
        if (!initf) {  // 22.3.7: time and date are loaded in initialization mode only
            sink_.guest_error(now, offset, std::string(offset == TR ? "RTC_TR" : "RTC_DR") + " written outside init mode (INITF = 0); ignored");
            return;
        }
        const uint64_t day = cal_.seconds / kDay;
        if (offset == TR) {
            const uint64_t sod = hour24(v, FMT.on(cr_)) * 3600ull + bcd(v, MNT, MNU) * 60ull + bcd(v, ST, SU);
            cal_.seconds = day * kDay + sod % kDay;
        } else {
            const Date d{bcd(v, YT, YU), bcd(v, MT, MU), bcd(v, DT, DU)};
            if (d.month < 1 || d.month > 12 || d.day < 1 || d.day > month_days(d.year, d.month) || WDU.get(v) == 0)
                sink_.guest_error(now, offset, "RTC_DR = " + hex(v) + ": not a valid date (RM0091 22.7.2)");
            cal_.seconds = days_of(d) * kDay + cal_.seconds % kDay;
            cal_.weekday = WDU.get(v);
            inits_ = d.year != 0;  // 22.7.4: INITS once the year is not 0
        }
        return;
    }
    case CR: {
        if (write_protected(offset, now)) return;
        uint32_t next = kCr.write(cr_, v) & ~kCr.bits(Access::w);  // ADD1H and SUB1H act below, not kept
        constexpr uint32_t kInitOnly = FMT.mask() | REFCKON.mask();  // 22.7.3 note: bits 6 and 4 in init mode only
        if (((next ^ cr_) & kInitOnly) && !initf) {
            sink_.guest_error(now, offset, "RTC_CR.FMT/REFCKON written outside init mode; kept");
            next = (next & ~kInitOnly) | (cr_ & kInitOnly);
        }
        if (((next ^ cr_) & WUCKSEL.mask()) && WUTE.on(cr_)) {
            sink_.guest_error(now, offset, "RTC_CR.WUCKSEL written while WUTE = 1 (WUTWF = 0); kept");
            next = WUCKSEL.put(next, WUCKSEL.get(cr_));
        }
        if (TSE.on(next) || TSIE.on(next)) sink_.unmodelled(now, offset, "RTC timestamp (TSE/TSIE) not modelled");
        if (REFCKON.on(next)) sink_.unmodelled(now, offset, "RTC reference clock detection (REFCKON) not modelled");
        if (COE.on(next) || OSEL.get(next)) sink_.unmodelled(now, offset, "RTC_OUT on PC13 (COE, OSEL) not modelled");
        settle(now);
        // 22.3.7 (daylight saving): ADD1H adds an hour, SUB1H subtracts one unless the hour is 0.
        if (ADD1H.on(v)) cal_.seconds = (cal_.seconds + 3600) % kCentury;  // (a day crossing keeps the weekday)
        if (SUB1H.on(v) && cal_.seconds % kDay >= 3600) cal_.seconds -= 3600;
        const bool wut_on = !WUTE.on(cr_) && WUTE.on(next);
        cr_ = next;
        if (!WUTE.on(cr_)) wut_start_ = kNever;
        if (wut_on) start_wakeup(now);
        update_exti(now);
        schedule(now);
        return;
    }
    case ISR: {
        // 22.7.4: the flags are cleared by writing 0 (rc_w0), writing 1 leaves them (RSF is not among
        // isr_flags_: it follows the shadow copies, below).
        isr_flags_ &= v | ~kIsr.bits(Access::rc_w0);
        const bool want_init = INIT.on(v), clear_rsf = !RSF.on(v) && (isr_read(now) & RSF.bit());
        if ((want_init != frozen_ || clear_rsf) && !write_protected(offset, now)) {
            if (clear_rsf) rsf_clear_at_ = now;
            if (want_init && !frozen_) {
                settle(now);
                frozen_ = true;  // 22.3.7: the calendar counters stop in initialization mode
                init_at_ = now;
            } else if (!want_init && frozen_) {
                // 22.3.7: on leaving init mode the prescalers restart from PREDIV_S and the
                // calendar counts again after 4 RTCCLK cycles; the shadows are copied anew.
                frozen_ = false;
                cal_.ssr = PREDIV_S.get(prer_);
                t0_ = now + (clock_hz_ ? cycles_to_ns(4, clock_hz_) : 0);
                rsf_clear_at_ = now;
                if (WUTE.on(cr_)) start_wakeup(now);
            }
        }
        update_exti(now);
        schedule(now);
        return;
    }
    case PRER:
        if (write_protected(offset, now)) return;
        if (!initf) {  // 22.7.5: written in initialization mode only
            sink_.guest_error(now, offset, "RTC_PRER written outside init mode (INITF = 0); ignored");
            return;
        }
        prer_ = kPrer.write(prer_, v);
        return;
    case WUTR:
        if (write_protected(offset, now)) return;
        if (WUTE.on(cr_) && !frozen_) {  // 22.7.6: written only while WUTWF = 1
            sink_.guest_error(now, offset, "RTC_WUTR written while WUTWF = 0 (WUTE = 1); ignored");
            return;
        }
        wutr_ = kWutr.write(wutr_, v);
        return;
    case ALRMAR:
    case ALRMASSR:
        if (write_protected(offset, now)) return;
        if (ALRAE.on(cr_) && !frozen_) {  // 22.7.7, 22.7.16: written only while ALRAWF = 1
            sink_.guest_error(now, offset, "RTC alarm A written while ALRAWF = 0 (ALRAE = 1); ignored");
            return;
        }
        if (offset == ALRMAR) alrmar_ = kAlrmar.write(alrmar_, v);
        else {
            alrmassr_ = kAlrmassr.write(alrmassr_, v);
            if (MASKSS.get(v)) sink_.unmodelled(now, offset, "RTC_ALRMASSR.MASKSS != 0: alarm A on sub-seconds not modelled (it matches on whole seconds)");
        }
        schedule(now);
        return;
    case SHIFTR:
        if (write_protected(offset, now)) return;
        sink_.unmodelled(now, offset, "RTC_SHIFTR (synchronisation shift) not modelled");
        return;
    case CALR:
        if (write_protected(offset, now)) return;
        calr_ = kCalr.write(calr_, v);
        if (calr_) sink_.unmodelled(now, offset, "RTC_CALR smooth calibration not modelled");
        return;
    case TAFCR:
        tafcr_ = kTafcr.write(tafcr_, v);
        if (tafcr_) sink_.unmodelled(now, offset, "RTC_TAFCR (tamper detection, PC13-PC15 control) not modelled");
        return;
    case TSTR:
    case TSDR:
    case TSSSR:
        sink_.guest_error(now, offset, "RTC timestamp register is read-only");
        return;
    default: break;
    }
    if (offset >= BKP0R && offset < BKP0R + 4 * kBackupRegisters) {  // 22.7.17: not write-protected by WPR
        bkp_[(offset - BKP0R) / 4] = kBkp.write(bkp_[(offset - BKP0R) / 4], v);
        return;
    }
    sink_.guest_error(now, offset, "RTC write of reserved offset: " + hex(v));
}

// 22.3.5 (programmable alarm): alarm A matches when every field whose MSKx is 0 equals the calendar's; it
// is checked at each ck_spre, so ALRAF is set when the second it names begins.
Time Stm32f0Rtc::next_alarm(Time now) const {
    if (!ALRAE.on(cr_) || frozen_ || clock_hz_ == 0 || clock_since_ == kNever) return kNever;
    const Calendar c = at(now);
    const bool fmt12 = FMT.on(cr_);
    const unsigned want_s = bcd(alrmar_, ST, SU), want_m = bcd(alrmar_, MNT, MNU), want_h = hour24(alrmar_, fmt12);
    const unsigned want_d = WDSEL.on(alrmar_) ? ADU.get(alrmar_) : bcd(alrmar_, ADT, ADU);
    const uint64_t first = c.seconds + 1;  // the next second the calendar reaches
    for (uint64_t day = first / kDay; day < first / kDay + 400; ++day) {
        if (!MSK4.on(alrmar_)) {
            const uint32_t wd = static_cast<uint32_t>((c.weekday - 1 + (day - c.seconds / kDay)) % 7 + 1);
            if (WDSEL.on(alrmar_) ? wd != want_d : date_of(day).day != want_d) continue;
        }
        const uint64_t from = day == first / kDay ? first % kDay : 0;
        for (unsigned h = 0; h < 24; ++h) {
            if ((!MSK3.on(alrmar_) && h != want_h) || h * 3600u + 3599u < from) continue;
            for (unsigned m = 0; m < 60; ++m) {
                if ((!MSK2.on(alrmar_) && m != want_m) || h * 3600u + m * 60u + 59u < from) continue;
                for (unsigned s = 0; s < 60; ++s) {
                    const uint64_t sod = h * 3600u + m * 60u + s;
                    if ((!MSK1.on(alrmar_) && s != want_s) || sod < from) continue;
                    return second_time(day * kDay + sod - cal_.seconds);
                }
            }
        }
    }
    return kNever;  // a date that never comes (day 31 in no month, a weekday 0)
}

// 22.3.6: the wakeup timer reloads WUT when WUTE is set and sets WUTF every WUT + 1 cycles of
// ck_wut: RTCCLK/16, /8, /4, /2 (WUCKSEL 0xx), ck_spre (10x), ck_spre with 2^16 added to WUT (11x).
void Stm32f0Rtc::start_wakeup(Time now) {
    wut_start_ = now;
    wut_fired_ = 0;
}

Time Stm32f0Rtc::next_wakeup() const {
    if (wut_start_ == kNever || !WUTE.on(cr_) || frozen_ || clock_hz_ == 0 || clock_since_ == kNever) return kNever;
    const unsigned sel = WUCKSEL.get(cr_);
    const uint64_t count = wutr_ + 1ull + (sel >= 6 ? 65536ull : 0ull);
    const uint64_t k = wut_fired_ + 1;
    if (sel < 4) {
        const uint64_t div = 16u >> sel;
        const Time s = std::max(wut_start_, clock_since_);
        const unsigned __int128 ns = static_cast<unsigned __int128>(k * count * div) * kNsPerS;
        return s + static_cast<Time>((ns + clock_hz_ - 1) / clock_hz_);
    }
    // The ck_spre ticks after the start: the j-th second after the anchor is second_time(j).
    const Time s = std::max(wut_start_, start());
    uint64_t j0 = 0;  // seconds of the anchor already passed at the start
    const uint64_t n = s <= start() ? 0 : static_cast<uint64_t>(static_cast<unsigned __int128>(s - start()) * clock_hz_ / kNsPerS / (PREDIV_A.get(prer_) + 1u));
    if (n > cal_.ssr) j0 = 1 + (n - cal_.ssr - 1) / (PREDIV_S.get(prer_) + 1ull);
    return second_time(j0 + k * count);
}

void Stm32f0Rtc::schedule(Time now) {
    alarm_due_ = next_alarm(now);
    wakeup_due_ = next_wakeup();
    const Time t = std::min(alarm_due_, wakeup_due_);
    if (t == kNever) sched_.cancel(event_);
    else sched_.at(event_, t);
}

void Stm32f0Rtc::on_event(Time t) {
    sync_clock();
    if (alarm_due_ <= t) {
        isr_flags_ |= ALRAF.bit();
        sink_.event(t, "rtc", "alarm A");
    }
    if (wakeup_due_ <= t) {
        isr_flags_ |= WUTF.bit();
        ++wut_fired_;
    }
    update_exti(t);
    // The wakeup timer's next period counts from its own start, so a settle here would not move it.
    schedule(t);
}

// 22.5 (RTC interrupts): alarm A on EXTI line 17 with ALRAIE, the wakeup timer on line 20 with
// WUTIE; each line follows its flag and enable, its rising edge sets the EXTI pending bit.
void Stm32f0Rtc::update_exti(Time now) {
    const bool alarm = ALRAF.on(isr_flags_) && ALRAIE.on(cr_), wakeup = WUTF.on(isr_flags_) && WUTIE.on(cr_);
    const uint32_t level = (alarm ? 1u : 0u) | (wakeup ? 4u : 0u);
    const uint32_t changed = level ^ exti_level_;
    exti_level_ = level;
    if (!exti_) return;
    if (changed & 1u) exti_(kExtiAlarm, alarm, now);
    if (changed & 4u) exti_(kExtiWakeup, wakeup, now);
}

}  // namespace hil
