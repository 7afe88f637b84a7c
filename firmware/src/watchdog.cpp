// SPDX-License-Identifier: MIT
// IWDG start and refresh, key sequence per RM0091 §25.3.2.
#include "watchdog.hpp"

#include "bounded_wait.hpp"
#include "regs/iwdg.hpp"

namespace watchdog {

bool start() {
    auto &w = iwdg::iwdg();
    w.KR.write(iwdg::Kr::KEY::of(iwdg::kKeyStart));   // also starts the LSI
    w.KR.write(iwdg::Kr::KEY::of(iwdg::kKeyAccess));
    w.PR.write(iwdg::Pr::PR::of(kPrescalerCode));
    w.RLR.write(iwdg::Rlr::RL::of(kReload));
    // The update crosses into the LSI domain: up to 5 LSI cycles (about 125 us).
    const bool done = wait_until([&] { return !w.SR.read().any(iwdg::Sr::PVU | iwdg::Sr::RVU); }, 20000u);
    w.KR.write(iwdg::Kr::KEY::of(iwdg::kKeyReload));
    return done;
}

void refresh() { iwdg::iwdg().KR.write(iwdg::Kr::KEY::of(iwdg::kKeyReload)); }

}  // namespace watchdog
