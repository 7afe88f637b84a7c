// SPDX-License-Identifier: MIT
// STM32F0 independent watchdog (IWDG), RM0091 section 25.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace iwdg {
enum Offset : uint32_t { KR = 0x00, PR = 0x04, RLR = 0x08, SR = 0x0C, WINR = 0x10 };
constexpr uint32_t kKeyStart = 0xCCCC, kKeyReload = 0xAAAA, kKeyAccess = 0x5555;  // RM0091 25.4.1
constexpr Field KEY{0, 16, Access::w}, kKrFields[] = {KEY};                          // IWDG_KR (25.4.1)
constexpr Field PRESCALER{0, 3}, kPrFields[] = {PRESCALER};                            // IWDG_PR (25.4.2): PR[2:0]
constexpr Field RELOAD{0, 12, Access::rw, 0xFFF}, kRlrFields[] = {RELOAD};             // IWDG_RLR (25.4.3): RL[11:0]
constexpr Field PVU{0, 1, Access::r}, RVU{1, 1, Access::r}, WVU{2, 1, Access::r};      // IWDG_SR (25.4.4)
constexpr Field kSrFields[] = {PVU, RVU, WVU};
constexpr Field WINDOW{0, 12, Access::rw, 0xFFF}, kWinrFields[] = {WINDOW};            // IWDG_WINR (25.4.5): WIN[11:0]
constexpr Reg kKr = reg("IWDG_KR", KR, kKrFields), kPr = reg("IWDG_PR", PR, kPrFields),
              kRlr = reg("IWDG_RLR", RLR, kRlrFields), kSr = reg("IWDG_SR", SR, kSrFields),
              kWinr = reg("IWDG_WINR", WINR, kWinrFields);
}  // namespace iwdg

class Stm32f0Iwdg : public BusBlock {
public:
    // lsi_hz: the LSI the watchdog counts (typically 40 kHz, datasheet 6.3.8: 30-50 kHz).
    // expire: called when the counter reaches 0, or on a reload outside the window.
    Stm32f0Iwdg(EventSink &sink, Scheduler &sched, std::function<void(Time, const char *)> expire, double lsi_hz = 40000);
    const char *name() const override { return "IWDG"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    bool running() const { return running_; }
    // Called when the start key (0xCCCC) starts the watchdog: the RCC forces the LSI on
    // (RM0091 6.2, watchdog clock).
    std::function<void(Time)> on_start;
    uint32_t counter(Time now) const;

private:
    Time tick() const;  // one counter decrement
    void reload(Time now);

    EventSink &sink_;
    Scheduler &sched_;
    std::function<void(Time, const char *)> expire_;
    double lsi_hz_;
    Scheduler::Id timeout_;
    bool running_ = false, unlocked_ = false;
    uint32_t pr_ = iwdg::kPr.reset(), rlr_ = iwdg::kRlr.reset(), winr_ = iwdg::kWinr.reset();
    uint32_t active_pr_ = 0;
    Time reloaded_at_ = 0;
    Time busy_until_[3] = {0, 0, 0};  // PVU, RVU, WVU: register update in the LSI domain
};

}  // namespace hil
