// SPDX-License-Identifier: MIT
// STM32F0 real-time clock (RTC), RM0091 section 22, as on the STM32F07x: the BCD calendar
// with its prescalers, init mode, write protection, shadow registers, alarm A, the wakeup
// timer and the five backup registers; the whole block lives in the backup domain.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace rtc {
constexpr uint32_t kBase = 0x40002800u;  // RM0091 2.2.2, APB1
// Register offsets (22.7).
enum Offset : uint32_t {
    TR = 0x00, DR = 0x04, CR = 0x08, ISR = 0x0C, PRER = 0x10, WUTR = 0x14, ALRMAR = 0x1C, WPR = 0x24,
    SSR = 0x28, SHIFTR = 0x2C, TSTR = 0x30, TSDR = 0x34, TSSSR = 0x38, CALR = 0x3C, TAFCR = 0x40,
    ALRMASSR = 0x44, BKP0R = 0x50,
};
constexpr unsigned kBackupRegisters = 5;  // RTC_BKP0R..RTC_BKP4R (22.7.17)
// RTC_TR (22.7.1), rw, reset 0; its time fields are RTC_ALRMAR's too (22.7.7)
constexpr Field SU{0, 4}, ST{4, 3}, MNU{8, 4}, MNT{12, 3}, HU{16, 4}, HT{20, 2}, PM{22};
constexpr Field kTrFields[] = {SU, ST, MNU, MNT, HU, HT, PM};
// RTC_DR (22.7.2), rw, reset 0x00002101: Monday 1 January 2000
constexpr Field DU{0, 4, Access::rw, 1}, DT{4, 2}, MU{8, 4, Access::rw, 1}, MT{12}, WDU{13, 3, Access::rw, 1}, YU{16, 4},
    YT{20, 4};
constexpr Field kDrFields[] = {DU, DT, MU, MT, WDU, YU, YT};
// RTC_CR (22.7.3), reset 0: rw but ADD1H and SUB1H, w (they act at once)
constexpr Field WUCKSEL{0, 3}, TSEDGE{3}, REFCKON{4}, BYPSHAD{5}, FMT{6}, ALRAE{8}, WUTE{10}, TSE{11}, ALRAIE{12},
    WUTIE{14}, TSIE{15}, ADD1H{16, 1, Access::w}, SUB1H{17, 1, Access::w}, BKP{18}, COSEL{19}, POL{20}, OSEL{21, 2},
    COE{23};
constexpr Field kCrFields[] = {WUCKSEL, TSEDGE, REFCKON, BYPSHAD, FMT,   ALRAE, WUTE, TSE,  ALRAIE,
                               WUTIE,   TSIE,   ADD1H,   SUB1H,   BKP,   COSEL, POL,  OSEL, COE};
// RTC_ISR (22.7.4): the write flags, INITS, INITF and RECALPF r; INIT rw; RSF and the event flags rc_w0
constexpr Field ALRAWF{0, 1, Access::r}, WUTWF{2, 1, Access::r}, SHPF{3, 1, Access::r}, INITS{4, 1, Access::r},
    RSF{5, 1, Access::rc_w0}, INITF{6, 1, Access::r}, INIT{7}, ALRAF{8, 1, Access::rc_w0}, WUTF{10, 1, Access::rc_w0},
    TSF{11, 1, Access::rc_w0}, TSOVF{12, 1, Access::rc_w0}, TAMP1F{13, 1, Access::rc_w0}, TAMP2F{14, 1, Access::rc_w0},
    TAMP3F{15, 1, Access::rc_w0}, RECALPF{16, 1, Access::r};
constexpr Field kIsrFields[] = {ALRAWF, WUTWF, SHPF,  INITS,  RSF,    INITF,  INIT,   ALRAF,
                                WUTF,   TSF,   TSOVF, TAMP1F, TAMP2F, TAMP3F, RECALPF};
// RTC_PRER (22.7.5), rw, reset 0x007F00FF: 127 and 255, 1 Hz from the LSE
constexpr Field PREDIV_S{0, 15, Access::rw, 0xFF}, PREDIV_A{16, 7, Access::rw, 0x7F}, kPrerFields[] = {PREDIV_S, PREDIV_A};
constexpr Field WUT{0, 16, Access::rw, 0xFFFF}, kWutrFields[] = {WUT};  // RTC_WUTR (22.7.6), reset 0xFFFF
// RTC_ALRMAR (22.7.7), rw, reset 0: RTC_TR's time fields with the masks and the date/weekday selection
constexpr Field MSK1{7}, MSK2{15}, MSK3{23}, ADU{24, 4}, ADT{28, 2}, WDSEL{30}, MSK4{31};
constexpr Field kAlrmarFields[] = {SU, ST, MSK1, MNU, MNT, MSK2, HU, HT, PM, MSK3, ADU, ADT, WDSEL, MSK4};
constexpr Field KEY{0, 8, Access::w}, kWprFields[] = {KEY};     // RTC_WPR (22.7.8)
constexpr Field SS{0, 16, Access::r}, kSsrFields[] = {SS};      // RTC_SSR (22.7.9)
constexpr Field SUBFS{0, 15, Access::w}, ADD1S{31, 1, Access::w}, kShiftrFields[] = {SUBFS, ADD1S};  // RTC_SHIFTR (22.7.10)
// RTC_TSTR, RTC_TSDR, RTC_TSSSR (22.7.11-22.7.13): RTC_TR's, RTC_DR's (no year) and RTC_SSR's fields, r
constexpr Field kTstrFields[] = {{0, 7, Access::r}, {8, 7, Access::r}, {16, 7, Access::r}},
                kTsdrFields[] = {{0, 6, Access::r}, {8, 8, Access::r}}, kTsssrFields[] = {SS};
// RTC_CALR (22.7.14), rw, reset 0
constexpr Field CALM{0, 9}, CALW16{13}, CALW8{14}, CALP{15}, kCalrFields[] = {CALM, CALW16, CALW8, CALP};
// RTC_TAFCR (22.7.15), rw, reset 0: the tamper inputs and the PC13-PC15 controls
constexpr Field TAMP1E{0}, TAMP1TRG{1}, TAMPIE{2}, TAMP2E{3}, TAMP2TRG{4}, TAMP3E{5}, TAMP3TRG{6}, TAMPTS{7},
    TAMPFREQ{8, 3}, TAMPFLT{11, 2}, TAMPPRCH{13, 2}, TAMPPUDIS{15}, PC13VALUE{18}, PC13MODE{19}, PC14VALUE{20},
    PC14MODE{21}, PC15VALUE{22}, PC15MODE{23};
constexpr Field kTafcrFields[] = {TAMP1E,   TAMP1TRG,  TAMPIE,    TAMP2E,   TAMP2TRG,  TAMP3E,
                                  TAMP3TRG, TAMPTS,    TAMPFREQ,  TAMPFLT,  TAMPPRCH,  TAMPPUDIS,
                                  PC13VALUE, PC13MODE, PC14VALUE, PC14MODE, PC15VALUE, PC15MODE};
// RTC_ALRMASSR (22.7.16), rw, reset 0
constexpr Field ALARM_SS{0, 15}, MASKSS{24, 4}, kAlrmassrFields[] = {ALARM_SS, MASKSS};
constexpr Field kBkpFields[] = {{0, 32}};  // RTC_BKPxR (22.7.17): BKP[31:0] rw
constexpr Reg kTr = reg("RTC_TR", TR, kTrFields), kDr = reg("RTC_DR", DR, kDrFields), kCr = reg("RTC_CR", CR, kCrFields),
              kIsr = reg("RTC_ISR", ISR, kIsrFields), kPrer = reg("RTC_PRER", PRER, kPrerFields),
              kWutr = reg("RTC_WUTR", WUTR, kWutrFields), kAlrmar = reg("RTC_ALRMAR", ALRMAR, kAlrmarFields),
              kWpr = reg("RTC_WPR", WPR, kWprFields), kSsr = reg("RTC_SSR", SSR, kSsrFields),
              kShiftr = reg("RTC_SHIFTR", SHIFTR, kShiftrFields), kTstr = reg("RTC_TSTR", TSTR, kTstrFields),
              kTsdr = reg("RTC_TSDR", TSDR, kTsdrFields), kTsssr = reg("RTC_TSSSR", TSSSR, kTsssrFields),
              kCalr = reg("RTC_CALR", CALR, kCalrFields), kTafcr = reg("RTC_TAFCR", TAFCR, kTafcrFields),
              kAlrmassr = reg("RTC_ALRMASSR", ALRMASSR, kAlrmassrFields), kBkp = reg("RTC_BKPxR", BKP0R, kBkpFields);
// RTC_WPR keys (22.3.7 write protection, 22.7.8)
constexpr uint32_t kKey1 = 0xCA, kKey2 = 0x53;
// The RTC's lines to EXTI (RM0091 11.2.5 table 35; all three on NVIC line 2).
constexpr unsigned kExtiAlarm = 17, kExtiTamperTimestamp = 19, kExtiWakeup = 20;
}  // namespace rtc

class Stm32f0Rtc : public BusBlock {
public:
    struct Clock {
        uint64_t hz;  // 0: no RTC clock (RTCEN clear, or the oscillator off)
        Time since;   // the clock runs from this time on
    };
    // clock: RTCCLK as RCC selects it; writable: PWR_CR.DBP; exti(line, level, now): the
    // alarm A, tamper/timestamp and wakeup lines to EXTI.
    Stm32f0Rtc(EventSink &sink, Scheduler &sched, std::function<Clock()> clock, std::function<bool()> writable,
               std::function<void(unsigned line, bool level, Time now)> exti);
    const char *name() const override { return "RTC"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    // A backup domain reset (RCC_BDCR.BDRST, power-on): every register to its reset value,
    // the backup registers cleared. A system reset does not reach the RTC (22.3.9).
    void reset(Time now) override;
    // Before RTCCLK changes (RCC: BDCR, LSI, HSE, a system reset): count up to now on the old clock.
    void clock_changing(Time now);
    // A system reset (22.3.8): RSF clears, so software waits for the next shadow copy; the
    // write protection locks again; the calendar, alarm and backup registers carry on.
    void system_reset(Time now);
    // After a change that may have touched RTCCLK: follow the new clock, schedule the alarm anew.
    void clock_changed(Time now);

private:
    // The calendar as counted: seconds since 2000-01-01 00:00:00 (mod 100 years), weekday 1-7.
    struct Calendar {
        uint64_t seconds;
        uint32_t weekday;
        uint32_t ssr;  // the synchronous prescaler's down-counter
    };
    Calendar at(Time now) const;          // the calendar at now, from the anchor
    uint64_t apre_ticks(Time now) const;  // ck_apre ticks since the anchor's start
    Time tick_time(uint64_t k) const;     // when the anchor's k-th ck_apre tick happens
    Time second_time(uint64_t j) const;   // when the j-th ck_spre after the anchor happens
    void settle(Time now);                // re-anchor at now (the prescaler phase is kept)
    void anchor(Time start, const Calendar &c);
    void on_event(Time t);
    void schedule(Time now);
    void sync_clock();
    Time start() const;  // when the anchor starts counting: max(t0_, the clock's since)
    void update_exti(Time now);
    bool write_protected(uint32_t offset, Time now);
    uint32_t tr_of(const Calendar &c) const;
    uint32_t dr_of(const Calendar &c) const;
    uint32_t isr_read(Time now) const;
    Time next_alarm(Time now) const;
    Time next_wakeup() const;
    void start_wakeup(Time now);

    EventSink &sink_;
    Scheduler &sched_;
    std::function<Clock()> clock_;
    std::function<bool()> writable_;
    std::function<void(unsigned, bool, Time)> exti_;
    Scheduler::Id event_;
    // The anchor: the calendar cal_ as it was at t0_; it counts on from max(t0_, clock.since).
    Time t0_ = 0;
    Calendar cal_{0, 1, 0};
    bool frozen_ = false;  // init mode: the counters stop
    uint64_t clock_hz_ = 0;       // RTCCLK as last seen
    Time clock_since_ = kNever;
    Time change_at_ = 0;          // when RTCCLK last may have changed (clock_changing)
    uint32_t cr_ = rtc::kCr.reset(), isr_flags_ = 0, prer_ = rtc::kPrer.reset(), wutr_ = rtc::kWutr.reset();
    uint32_t alrmar_ = rtc::kAlrmar.reset(), alrmassr_ = rtc::kAlrmassr.reset(), calr_ = rtc::kCalr.reset(), tafcr_ = rtc::kTafcr.reset();
    uint32_t bkp_[rtc::kBackupRegisters] = {};
    bool inits_ = false;
    Time init_at_ = kNever;    // INIT set (INITF follows after 2 RTCCLK cycles)
    Time rsf_clear_at_ = 0;    // RSF cleared by software (set again after 2 RTCCLK cycles)
    unsigned wpr_state_ = 0;   // 0 locked, 1 first key seen, 2 unlocked
    bool shadow_locked_ = false;
    uint32_t shadow_tr_ = 0, shadow_dr_ = 0;  // frozen by a read of SSR or TR until DR is read
    Time alarm_due_ = kNever;  // the next ck_spre at which alarm A matches
    // The wakeup timer: enabled at wut_start_, it fires every period; fired counts the events.
    Time wut_start_ = kNever;
    uint64_t wut_fired_ = 0;
    Time wakeup_due_ = kNever;
    uint32_t exti_level_ = 0;  // bit 0 alarm, bit 2 wakeup
};

}  // namespace hil
