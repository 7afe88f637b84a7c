// SPDX-License-Identifier: MIT
// STM32F0 reset and clock control (RCC), RM0091 section 6.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace rcc {
// Register offsets, RM0091 6.4.
enum Offset : uint32_t {
    CR = 0x00, CFGR = 0x04, CIR = 0x08, APB2RSTR = 0x0C, APB1RSTR = 0x10, AHBENR = 0x14,
    APB2ENR = 0x18, APB1ENR = 0x1C, BDCR = 0x20, CSR = 0x24, AHBRSTR = 0x28, CFGR2 = 0x2C,
    CFGR3 = 0x30, CR2 = 0x34,
};
// RCC_CR (6.4.1)
constexpr Field HSION{0}, HSIRDY{1}, HSITRIM{3, 5}, HSICAL{8, 8}, HSEON{16}, HSERDY{17}, HSEBYP{18},
    CSSON{19}, PLLON{24}, PLLRDY{25};
// RCC_CIR (6.4.3): ready flags 0..6 and CSSF 7; their enables at +8 (CSS has none); clear bits at +16
constexpr Field LSIRDYF{0}, LSERDYF{1}, HSIRDYF{2}, HSERDYF{3}, PLLRDYF{4}, HSI14RDYF{5}, HSI48RDYF{6}, CSSF{7};
constexpr unsigned kCirEnableShift = 8, kCirClearShift = 16;
constexpr uint32_t kCirReadyFlags = 0x7Fu;
// RCC_CFGR (6.4.2)
constexpr Field SW{0, 2}, SWS{2, 2}, HPRE{4, 4}, PPRE{8, 3}, ADCPRE{14}, PLLSRC{15, 2}, PLLXTPRE{17},
    PLLMUL{18, 4}, MCO{24, 4}, MCOPRE{28, 3}, PLLNODIV{31};
// RCC_CFGR2 (6.4.12)
constexpr Field PREDIV{0, 4};
// RCC_CFGR3 (6.4.13)
constexpr Field USART1SW{0, 2}, I2C1SW{4}, CECSW{6}, USBSW{7}, ADCSW{8}, USART2SW{16, 2};
// RCC_CR2 (6.4.14)
constexpr Field HSI14ON{0}, HSI14RDY{1}, HSI14DIS{2}, HSI14TRIM{3, 5}, HSI48ON{16}, HSI48RDY{17};
constexpr uint32_t kHsi14TrimReset = 16;  // 6.4.14: CR2 resets to 0xXX00 XX80
// RCC_CSR (6.4.10)
constexpr Field LSION{0}, LSIRDY{1}, RMVF{24}, OBLRSTF{25}, PINRSTF{26}, PORRSTF{27}, SFTRSTF{28},
    IWDGRSTF{29}, WWDGRSTF{30}, LPWRRSTF{31};
// RCC_BDCR (6.4.9), in the backup domain: written only with PWR_CR.DBP set, kept over a
// system reset, cleared by BDRST (or a power-on reset).
constexpr Field LSEON{0}, LSERDY{1}, LSEBYP{2}, LSEDRV{3, 2}, RTCSEL{8, 2}, RTCEN{15}, BDRST{16};
constexpr uint32_t kBdcrWritable = LSEON.mask() | LSEBYP.mask() | LSEDRV.mask() | RTCSEL.mask() | RTCEN.mask() | BDRST.mask();
// RTCSEL's encoding: none, LSE, LSI, HSE/32.
enum RtcSource : uint32_t { kRtcNone = 0, kRtcLse = 1, kRtcLsi = 2, kRtcHseDiv32 = 3 };
constexpr uint64_t kLseHz = 32'768, kLsiHz = 40'000;  // DS9826 6.3.6, 6.3.8 (LSI typical)
// MCO[3:0] (6.4.2): the clock MCO selects; 9-15 are reserved.
enum McoSource : uint32_t {
    kMcoNone = 0, kMcoHsi14 = 1, kMcoLsi = 2, kMcoLse = 3, kMcoSysclk = 4, kMcoHsi = 5, kMcoHse = 6, kMcoPll = 7, kMcoHsi48 = 8,
};
// SYSCLK sources as SW/SWS encode them.
enum Source : uint32_t { kHsi = 0, kHse = 1, kPll = 2, kHsi48 = 3 };
}  // namespace rcc

// Oscillator and PLL start-up times, STM32F072 datasheet 6.3.7-6.3.10 (maximum values).
struct RccTiming {
    Time hsi_startup = 2'000;        // tsu(HSI) 2 us
    Time hsi14_startup = 1'000;      // tsu(HSI14) 1 us
    Time hsi48_startup = 6'000;      // tsu(HSI48) 6 us
    Time lsi_startup = 85'000;       // tsu(LSI) 85 us
    Time hse_startup = 2'000'000;    // tsu(HSE) 2 ms, 8 MHz crystal
    Time pll_lock = 200'000;         // tLOCK 200 us
    uint64_t hse_hz = 8'000'000;     // crystal on OSC_IN/OSC_OUT
    Time lse_startup = 2'000'000'000;  // tsu(LSE) 2 s (DS9826 6.3.6, typical)
    // Whether the board fits a 32.768 kHz crystal on OSC32_IN/OSC32_OUT (or, with LSEBYP, drives
    // OSC32_IN from an external 32.768 kHz clock): without one LSERDY never sets.
    bool lse_crystal = true;
};

class Stm32f0Rcc : public BusBlock {
public:
    // clocks_changed is called after SYSCLK, HCLK or PCLK change (now = time of change).
    Stm32f0Rcc(EventSink &sink, Scheduler &sched, std::function<void(Time)> clocks_changed, RccTiming timing = {});
    const char *name() const override { return "RCC"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // Why the last reset happened, for CSR (RM0091 6.4.10).
    // Standby: the power reset of a wake-up from Standby (RM0091 6.1.2).
    enum class ResetCause { PowerOn, Pin, Software, Iwdg, Wwdg, LowPower, Standby };
    void system_reset(Time now, ResetCause cause);

    uint64_t sysclk_hz() const;
    uint64_t hclk_hz() const;
    uint64_t pclk_hz() const;
    // Timer kernel clock: PCLK, doubled when the APB prescaler is not 1 (RM0091 6.2, fig. 12).
    uint64_t timclk_hz() const;
    uint64_t i2c1_clk_hz() const;
    uint64_t usart1_clk_hz() const;
    uint64_t usart2_clk_hz() const;  // CFGR3.USART2SW (STM32F07x)
    // The ADC clock ADC_CFGR2.CKMODE selects (RM0091 13.3.5, 6.2.4): 0 the dedicated 14 MHz
    // HSI14, running while HSI14ON is set or, unless HSI14DIS is set, when the ADC asks for
    // it (its start-up falls within the ADC's power-up); 1 PCLK/2; 2 PCLK/4.
    uint64_t adc_clk_hz(uint32_t ckmode) const;
    bool enabled_ahb(unsigned bit) const { return (ahbenr_ >> bit) & 1u; }
    bool enabled_apb1(unsigned bit) const { return (apb1enr_ >> bit) & 1u; }
    bool enabled_apb2(unsigned bit) const { return (apb2enr_ >> bit) & 1u; }
    // Called with (register offset, bit) when software pulses a peripheral reset bit.
    std::function<void(uint32_t, unsigned, Time)> on_peripheral_reset;
    // Fault insertion: while it holds, the HSE crystal does not oscillate (HSERDY stays 0,
    // a PLL fed from HSE does not lock).
    std::function<bool(Time)> crystal_fails;
    // Fault insertion: a PLL switched on while it holds does not lock (PLLRDY stays 0 and
    // SYSCLK cannot switch to it, RM0091 6.2.3, 6.2.6). Asked at the PLLON time: a PLL that
    // has locked keeps its lock.
    std::function<bool(Time)> pll_fails;
    // The crystal stopped at `now` (call when crystal_fails starts to hold). With CSSON the
    // clock security system (6.2.7) sets CSSF, raises the NMI, stops HSE (and a PLL fed by
    // it) and moves SYSCLK to HSI; without it a SYSCLK fed by HSE has no clock left.
    void crystal_stopped(Time now);
    // The IWDG was started (its key 0xCCCC): RM0091 6.2, watchdog clock: "the LSI
    // oscillator is forced ON and cannot be disabled", until the next system reset.
    void force_lsi_on(Time now);
    // The RTC clock RTCSEL selects (6.2.8) while RTCEN is set: its frequency and the time
    // from which it runs (an oscillator's ready time, possibly later than now); hz 0 if none.
    struct RtcClock {
        uint64_t hz;
        Time since;
    };
    RtcClock rtc_clock() const;
    // MCO (6.2.13; CFGR MCO, MCOPRE, PLLNODIV, 6.4.2): the frequency of the clock MCO puts out
    // at now, 0 for none or a source that is not running, and the next time that may change
    // without a register access (the source becoming ready; kNever if nothing is due).
    struct McoClock {
        uint64_t hz;
        Time changes_at;
    };
    McoClock mco_clock(Time now) const;
    // Stop and Standby (RM0091 5.3.5, 5.3.6): every clock of the 1.8 V domain stops, the PLL,
    // HSI, HSI14, HSI48 and HSE are switched off (their ready bits drop); the LSI and LSE run
    // on. SYSCLK, HCLK and PCLK read 0 Hz until exit_stop. exit_stop (the wake-up from Stop,
    // 5.3.5, 6.2.6): HSI on and SYSCLK, SW = SWS = HSI; the prescalers keep their settings.
    void enter_stop(Time now);
    void exit_stop(Time now);
    bool stopped() const { return stopped_; }
    // Whether the backup domain takes writes (PWR_CR.DBP, RM0091 5.1.4); unset: it does not.
    std::function<bool()> backup_writable;
    // Called before anything that may change the RTC clock (BDCR, LSI, HSE, a system reset),
    // so that the RTC settles its calendar on the old clock first.
    std::function<void(Time)> rtc_clock_changing;
    // A backup domain reset by BDRST (6.1.3): the RTC and its backup registers reset too.
    std::function<void(Time)> on_backup_reset;
    // RCC_CRS interrupt (NVIC line 4): ready flags with their enables; NMI: CSSF.
    std::function<void(bool)> irq;
    std::function<void(bool)> nmi;

private:
    bool ready(rcc::Source s, Time now) const;
    void settle(Time now);
    void try_switch(Time now);
    Time ready_at(unsigned flag) const;  // when the oscillator of CIR flag `flag` becomes ready
    void check_ready(Time now);
    void update_irq();
    uint64_t pll_hz() const;
    uint64_t source_hz(uint32_t sws) const;
    void run_lsi(Time now);
    void write_bdcr(uint32_t v, Time now);
    Time lse_startup() const;  // start or stop the LSI as LSION and the IWDG's forcing want

    EventSink &sink_;
    Scheduler &sched_;
    std::function<void(Time)> clocks_changed_;
    RccTiming timing_;
    Scheduler::Id switch_event_, ready_event_;
    // Time at which each oscillator was switched on (kNever = off).
    Time hsi_on_ = 0, hse_on_ = kNever, pll_on_ = kNever, hsi48_on_ = kNever, hsi14_on_ = kNever, lsi_on_ = kNever,
         lse_on_ = kNever;
    uint32_t cr_bits_ = 0;   // stored writable bits of CR (trim)
    uint32_t cfgr_ = 0, cfgr2_ = 0, cfgr3_ = 0, cir_ = 0;
    uint32_t cr2_bits_ = 0;  // stored writable bits of CR2 besides the enables (HSI14DIS, HSI14TRIM)
    uint32_t ahbenr_ = 0, apb1enr_ = 0, apb2enr_ = 0, ahbrstr_ = 0, apb1rstr_ = 0, apb2rstr_ = 0, bdcr_ = 0;
    uint32_t csr_flags_ = 0;
    uint32_t sws_ = rcc::kHsi;
    bool hse_bypass_ = false;
    bool css_on_ = false;
    bool lsion_ = false;      // RCC_CSR.LSION as software wrote it
    bool lsi_forced_ = false;  // a started IWDG holds the LSI on (force_lsi_on)
    uint32_t ready_seen_ = 0;  // CIR flag bits whose oscillator's start-up has been looked at
    bool irq_level_ = false, nmi_level_ = false;
    bool stopped_ = false;  // in Stop or Standby: no 1.8 V domain clock
};

}  // namespace hil
