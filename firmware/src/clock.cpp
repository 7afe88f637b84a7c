// SPDX-License-Identifier: MIT
// System clock set-up: RM0091 §6.2 (clocks: PLL, system clock selection) and §3 (flash wait states).
#include "clock.hpp"

#include "board.hpp"
#include "bounded_wait.hpp"
#include "regs/flash.hpp"
#include "regs/rcc.hpp"

namespace clock {
namespace {

using rcc::Cfgr;
using rcc::Cr;

// Ready bits settle within the PLL lock time (datasheet: t_LOCK <= 200 us, i.e.
// 1600 HSI cycles); each poll is several cycles, so this bound is >= 10x the need.
constexpr uint32_t kReadyWaitIterations = 20'000;
// The crystal's start-up is up to a few ms (2 ms typical): 20k polls of >= 8 HSI cycles
// are >= 20 ms before the firmware gives up on it.
constexpr uint32_t kHseWaitIterations = 20'000;

bool wait_sws(uint32_t source) {
    auto &r = rcc::regs();
    return wait_until([&] { return Cfgr::SWS::get(r.cfgr.read()) == source; }, kReadyWaitIterations);
}

// Every failure leaves SYSCLK on HSI.
constexpr ClockResult failed(ClockError error) { return {error, board::kHsiHz, false}; }

bool switch_sysclk(uint32_t source) {
    rcc::regs().cfgr.modify(Cfgr::SW::mask, Cfgr::SW::of(source));
    return wait_sws(source);
}

// The PLL input: HSI / 2 (a fixed divider), or the crystal divided by PREDIV to the same
// 4 MHz, so either source gives 48 MHz at the same PLLMUL.
constexpr uint32_t kPllInputHz = board::kHsiHz / 2u;
constexpr uint32_t kHsePrediv = board::kHasCrystal ? board::kHseHz / kPllInputHz : 1u;
static_assert(!board::kHasCrystal || (board::kHseHz >= 4'000'000 && board::kHseHz <= 32'000'000 &&
                                      board::kHseHz % kPllInputHz == 0),
              "board file: a crystal of 4..32 MHz (datasheet, HSE oscillator) in steps of 4 MHz");

// PLL input 4 MHz (HSE / PREDIV, or HSI / 2), x12 = 48 MHz; AHB and APB undivided.
// The PLL must be off. Returns false if it does not lock (then it is off again).
bool start_pll_48mhz(uint32_t pllsrc) {
    auto &r = rcc::regs();
    constexpr uint32_t kPllFactor = board::kSysclkHz / kPllInputHz;
    static_assert(kPllFactor == 12, "48 MHz from a 4 MHz PLL input needs PLLMUL x12");
    static_assert(Cfgr::pllmul(kPllFactor) == 0b1010, "RM0091 §6.4.2: PLLMUL 1010 = x12");
    r.cfgr2.write(rcc::Cfgr2::PREDIV::of(kHsePrediv - 1u));  // 0000 = /1, 0001 = /2, ...; HSI / 2 ignores it
    r.cfgr.modify(Cfgr::PLLSRC::mask | Cfgr::PLLXTPRE | Cfgr::PLLMUL::mask | Cfgr::HPRE::mask | Cfgr::PPRE::mask,
                  Cfgr::PLLSRC::of(pllsrc) | Cfgr::PLLMUL::of(Cfgr::pllmul(kPllFactor)) |
                      Cfgr::HPRE::of(Cfgr::kHpreDiv1) | Cfgr::PPRE::of(Cfgr::kPpreDiv1));
    r.cr.set(Cr::PLLON);
    if (wait_until([&] { return r.cr.read().any(Cr::PLLRDY); }, kReadyWaitIterations)) return true;
    r.cr.clear(Cr::PLLON);
    return false;
}

// A board without a crystal (board file: HSE 0 Hz) runs from HSI; that is no failure.
bool start_crystal() {
    if constexpr (!board::kHasCrystal) return false;
    auto &r = rcc::regs();
    r.cr.set(Cr::HSEON);
    const bool ready = wait_until([&] { return r.cr.read().any(Cr::HSERDY); }, kHseWaitIterations);
    if (!ready) r.cr.clear(Cr::HSEON);
    return ready;
}

volatile bool g_crystal_lost = false;

}  // namespace

bool crystal_lost() { return g_crystal_lost; }

ClockResult configure_sysclk_48mhz() {
    auto &r = rcc::regs();
    // Known start: HSI running and selected, PLL off (the PLL may only be configured
    // while it is off, RM0091 §6.2 "PLL"). After a reset this is already the state.
    if (!wait_until([&] { return r.cr.read().any(Cr::HSIRDY); }, kReadyWaitIterations))
        return failed(ClockError::HsiNotReady);
    if (Cfgr::SWS::get(r.cfgr.read()) != Cfgr::kClockHsi && !switch_sysclk(Cfgr::kClockHsi))
        return failed(ClockError::SwitchToHsi);
    if (r.cr.read().any(Cr::PLLON)) {
        r.cr.clear(Cr::PLLON);
        if (!wait_until([&] { return !r.cr.read().any(Cr::PLLRDY); }, kReadyWaitIterations))
            return failed(ClockError::PllNotStopped);
    }

    // One wait state and prefetch before SYSCLK exceeds 24 MHz; the new latency must
    // be read back before the switch (RM0091 §3 "Read operations", §3.5.1).
    auto &f = flash::regs();
    f.acr.modify(flash::Acr::LATENCY::mask | flash::Acr::PRFTBE,
                 flash::Acr::LATENCY::of(flash::Acr::kOneWaitState) | flash::Acr::PRFTBE);
    if (!wait_until([&] { return flash::Acr::LATENCY::get(f.acr.read()) == flash::Acr::kOneWaitState; },
                    kReadyWaitIterations))
        return failed(ClockError::FlashLatency);

    // The crystal first (tsu(HSE) 2 ms typical, datasheet table 36); without it, HSI.
    const bool hse = start_crystal();

    if (!start_pll_48mhz(hse ? Cfgr::kPllSrcHsePrediv : Cfgr::kPllSrcHsiDiv2)) return failed(ClockError::PllNotLocked);

    if (!switch_sysclk(Cfgr::kClockPll)) {
        // Leave the ambiguous state: back to HSI; the caller treats SYSCLK as 8 MHz.
        switch_sysclk(Cfgr::kClockHsi);
        return failed(ClockError::SwitchToPll);
    }
    // Watch the crystal from now on (RM0091 §6.2.7): if it stops, the hardware moves SYSCLK
    // to HSI and raises the NMI, whose handler below brings back 48 MHz from HSI.
    if (hse) r.cr.set(Cr::CSSON);
    return {ClockError::None, board::kSysclkHz, board::kHasCrystal && !hse};
}

namespace {

// The board's blocks on each bus (RM0091 §6.4.6-6.4.8): DMA1 and the GPIO ports in use; the
// ESC timer (TIM1 on APB2), the sensor I2C bus, the gyro's SPI bus, the link USART; SYSCFG.
constexpr reg::Bits<rcc::Ahbenr> kAhbEnables = rcc::Ahbenr::DMAEN | rcc::Ahbenr::iopen_ports(board::kPortsInUse);
constexpr reg::Bits<rcc::Apb1enr> kApb1Enables =
    (board::kEscTimer == 2   ? rcc::Apb1enr::TIM2EN
     : board::kEscTimer == 3 ? rcc::Apb1enr::TIM3EN
                             : reg::Bits<rcc::Apb1enr>()) |
    (board::kSensorI2c == 1 ? rcc::Apb1enr::I2C1EN : rcc::Apb1enr::I2C2EN) |
    (board::kGyroOnSpi && board::kGyroSpi == 2 ? rcc::Apb1enr::SPI2EN : reg::Bits<rcc::Apb1enr>()) |
    (board::kLinkUsart == 2 || (board::kRcSbus && board::kRcUsart == 2) ? rcc::Apb1enr::USART2EN : reg::Bits<rcc::Apb1enr>()) |
    (board::kPeriodTimer == 7 ? rcc::Apb1enr::TIM7EN : reg::Bits<rcc::Apb1enr>());
constexpr reg::Bits<rcc::Apb2enr> kApb2Enables =
    (board::kEscTimer == 1 ? rcc::Apb2enr::TIM1EN : reg::Bits<rcc::Apb2enr>()) |
    (board::kGyroOnSpi && board::kGyroSpi == 1 ? rcc::Apb2enr::SPI1EN : reg::Bits<rcc::Apb2enr>()) |
    (board::kLinkUsart == 1 || (board::kRcSbus && board::kRcUsart == 1) ? rcc::Apb2enr::USART1EN : reg::Bits<rcc::Apb2enr>()) |
    rcc::Apb2enr::SYSCFGCOMPEN;

}  // namespace

bool handle_css_nmi() {
    auto &r = rcc::regs();
    if (!r.cir.read().any(rcc::Cir::CSSF)) return false;
    r.cir.set(rcc::Cir::CSSC);
    g_crystal_lost = true;
    r.cr.clear(Cr::HSEON);
    if (start_pll_48mhz(Cfgr::kPllSrcHsiDiv2)) switch_sysclk(Cfgr::kClockPll);
    return true;
}

void enable_peripheral_clocks() {
    auto &r = rcc::regs();
    r.ahbenr.set(kAhbEnables);
    r.apb1enr.set(kApb1Enables);
    r.apb2enr.set(kApb2Enables);
    // Read back: the enable has reached the RCC before the first peripheral access.
    (void)r.ahbenr.read();
    (void)r.apb1enr.read();
    (void)r.apb2enr.read();
}

}  // namespace clock
