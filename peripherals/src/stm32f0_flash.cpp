// SPDX-License-Identifier: MIT
// STM32F0 flash interface: access control (latency, prefetch), the unlock key
// sequence and lock. Programming and erase are not modelled yet and say so.
// RM0091 section 3.5.
#include "hil/stm32f0_flash.hpp"

namespace hil {
using namespace flash;

void Stm32f0Flash::reset(Time) {
    acr_ = PRFTBE.bit() | PRFTBS.bit();  // RM0091 3.5.1: ACR reset value 0x0000 0030
    cr_ = LOCK.bit();                    // RM0091 3.5.5: CR reset value 0x0000 0080
    sr_ = ar_ = 0;
    key_step_ = 0;
    keys_broken_ = false;
}

uint32_t Stm32f0Flash::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case ACR: return acr_;
    case KEYR: case OPTKEYR: return 0;  // write-only
    case SR: return sr_;
    case CR: return cr_;
    case AR: return ar_;
    case OBR: return 0xFFFFFF00u;  // erased option bytes: RDPRT level 0, user and data bits 1 (RM0091 3.5.7)
    case WRPR: return 0xFFFFFFFFu;                  // no page write-protected
    }
    sink_.guest_error(now, offset, "FLASH read of reserved offset");
    return 0;
}

void Stm32f0Flash::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    switch (offset) {
    case ACR:
        // PRFTBS follows PRFTBE; LATENCY values above 1 are reserved (RM0091 3.5.1).
        if (LATENCY.get(v) > 1) sink_.guest_error(now, offset, "FLASH_ACR.LATENCY > 1 is reserved");
        acr_ = (v & (LATENCY.mask() | PRFTBE.mask())) | (PRFTBE.on(v) ? PRFTBS.bit() : 0);
        return;
    case KEYR:
        // RM0091 3.2.2: KEY1 then KEY2 unlocks; any wrong sequence locks until reset.
        if (keys_broken_ || !LOCK.on(cr_)) { keys_broken_ = true; return; }
        if (key_step_ == 0 && v == kKey1) { key_step_ = 1; return; }
        if (key_step_ == 1 && v == kKey2) { cr_ &= ~LOCK.bit(); key_step_ = 0; return; }
        keys_broken_ = true;
        sink_.guest_error(now, offset, "FLASH_KEYR: wrong key sequence, flash locked until reset");
        return;
    case OPTKEYR: sink_.guest_error(now, offset, "FLASH option-byte programming not modelled"); return;
    case SR: sr_ &= ~(v & (EOP.mask() | WRPRTERR.mask() | PGERR.mask())); return;  // write-1-to-clear
    case CR:
        if (LOCK.on(cr_)) {
            if (LOCK.on(v)) return;
            sink_.guest_error(now, offset, "FLASH_CR written while locked");
            return;
        }
        cr_ = v & (PG.mask() | PER.mask() | MER.mask() | OPTPG.mask() | OPTER.mask() | LOCK.mask() | ERRIE.mask() | EOPIE.mask());
        if (v & (PG.mask() | PER.mask() | MER.mask() | STRT.mask() | OPTPG.mask() | OPTER.mask()))
            sink_.guest_error(now, offset, "FLASH program/erase not modelled yet");
        return;
    case AR: ar_ = v; return;
    }
    sink_.guest_error(now, offset, "FLASH write of read-only or reserved offset");
}

}  // namespace hil
