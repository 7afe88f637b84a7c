// SPDX-License-Identifier: MIT
// STM32F0 flash interface, RM0091 section 3: access control (latency, prefetch), the
// unlock key sequence and lock (3.2.2, 3.5.2), half-word programming, page and mass
// erase (3.2.2), BSY / EOP / PGERR / WRPRTERR (3.5.4) and the FLASH interrupt (EOPIE,
// ERRIE). Option-byte programming is not modelled and says so.
#include "hil/stm32f0_flash.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace hil {
using namespace flash;

namespace {
constexpr uint32_t kErased16 = 0xFFFFu;
constexpr uint32_t kRegBase = 0x40022000u;  // the sink adds this to register offsets
// Option byte n (0 RDP, 1 USER, 2 DATA0, 3 DATA1, 4..7 WRP0..3): the low byte of half-word n.
constexpr uint32_t option_byte(const uint32_t (&words)[kOptionWords], unsigned n) {
    return (words[n / 2] >> (16 * (n % 2))) & 0xFFu;
}
std::string hex(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}
}  // namespace

Stm32f0Flash::Stm32f0Flash(EventSink &sink, Scheduler &sched, IrqFn irq, FlashArray array, FlashTiming timing)
    : TimedBlock("FLASH", sink, sched, std::move(irq), {}), array_(std::move(array)), timing_(timing) {
    reset(0);
}

void Stm32f0Flash::reset(Time) {
    acr_ = kAcr.reset();
    cr_ = kCr.reset();
    sr_ = kSr.reset();
    ar_ = kAr.reset();
    key_step_ = 0;
    keys_broken_ = false;
    sched_.cancel(event_);
    drive_irq(false);
}

void Stm32f0Flash::update_irq() {
    drive_irq((EOPIE.on(cr_) && EOP.on(sr_)) || (ERRIE.on(cr_) && (PGERR.on(sr_) || WRPRTERR.on(sr_))));
}

// SR's BSY and EOP change at the scheduled end of a programming or erase operation.
bool Stm32f0Flash::read_is_stable(uint32_t offset, Time, Time &) {
    switch (offset) {
    case ACR: case KEYR: case OPTKEYR: case SR: case CR: case AR: case OBR: case WRPR: return true;
    default: return false;
    }
}

uint32_t Stm32f0Flash::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case ACR: return kAcr.read(acr_);
    case KEYR: return kKeyr.read(0);
    case OPTKEYR: return kOptkeyr.read(0);
    case SR: return kSr.read(sr_);
    case CR: return kCr.read(cr_);
    case AR: return kAr.read(ar_);
    case OBR: {  // RDPRT = 00 (level 0), OPTERR 0
        uint32_t v = USER.put(0, option_byte(kFactoryOptions, 1));
        v = DATA0.put(v, option_byte(kFactoryOptions, 2));
        return kObr.read(DATA1.put(v, option_byte(kFactoryOptions, 3)));
    }
    case WRPR: {  // WRP0..WRP3 from the low byte up, a 1 bit leaves its pages writable
        uint32_t wrp = 0;
        for (unsigned n = 0; n < 4; ++n) wrp |= option_byte(kFactoryOptions, 4 + n) << (8 * n);
        return kWrpr.read(wrp);
    }
    }
    sink_.guest_error(now, offset, "FLASH read of reserved offset");
    return 0;
}

void Stm32f0Flash::begin(Time now, double seconds, const char *what) {
    sr_ |= BSY.bit();
    sched_.at(event_, now + static_cast<Time>(std::llround(seconds * 1e9)));
    sink_.event(now, "flash", what);
}

// An erase that does not end in its time (a fault): BSY stays set until the hold's end.
void Stm32f0Flash::hold_erase(Time now, double seconds) {
    const Time until = erase_held_until ? erase_held_until(now) : now;
    if (until <= now + static_cast<Time>(std::llround(seconds * 1e9))) return;
    sched_.at(event_, until);
    sink_.event(now, "flash", "the erase does not complete in its time: BSY stays set");
}

void Stm32f0Flash::on_event(Time t) {
    // The operation ends: BSY and STRT clear, EOP is set (RM0091 3.5.4).
    sr_ = (sr_ & ~BSY.bit()) | EOP.bit();
    cr_ &= ~STRT.bit();
    sink_.event(t, "flash", "operation complete (EOP)");
    update_irq();
}

void Stm32f0Flash::start_erase(Time now) {
    std::vector<uint8_t> ones;
    if (MER.on(cr_)) {
        ones.assign(kSize, 0xFF);
        array_.store(0, ones.data(), kSize);
        begin(now, timing_.mass_erase_s, "mass erase");
        hold_erase(now, timing_.mass_erase_s);
        return;
    }
    // PER: FLASH_AR holds any address inside the page (RM0091 3.5.6).
    if (ar_ < kBase || ar_ - kBase >= kSize) {
        sink_.guest_error(now, CR, "FLASH page erase with FLASH_AR " + hex(ar_) + " outside main flash; nothing erased");
        sr_ |= WRPRTERR.bit();  // conservative: flagged as an error, nothing happens
        update_irq();
        return;
    }
    const uint32_t page = (ar_ - kBase) / kPageSize;
    ones.assign(kPageSize, 0xFF);
    array_.store(page * kPageSize, ones.data(), kPageSize);
    begin(now, timing_.page_erase_s, ("page erase " + std::to_string(page) + " at " + hex(kBase + page * kPageSize)).c_str());
    hold_erase(now, timing_.page_erase_s);
}

void Stm32f0Flash::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    if (busy() && (offset == CR || offset == AR)) {
        // The interface refuses new work while BSY (RM0091 3.2.2: check BSY first).
        sink_.guest_error(now, offset, "FLASH_CR/FLASH_AR written while BSY; ignored");
        return;
    }
    switch (offset) {
    case ACR:
        // PRFTBS follows PRFTBE; LATENCY values above 1 are reserved (RM0091 3.5.1).
        if (LATENCY.get(v) > 1) sink_.guest_error(now, offset, "FLASH_ACR.LATENCY > 1 is reserved");
        acr_ = kAcr.write(acr_, v);
        acr_ = PRFTBS.put(acr_, PRFTBE.get(acr_));
        return;
    case KEYR:
        // RM0091 3.2.2: KEY1 then KEY2 unlocks; any wrong sequence locks until reset.
        if (keys_broken_ || !LOCK.on(cr_)) { keys_broken_ = true; return; }
        if (key_step_ == 0 && v == kKey1) { key_step_ = 1; return; }
        if (key_step_ == 1 && v == kKey2) { cr_ &= ~LOCK.bit(); key_step_ = 0; return; }
        keys_broken_ = true;
        sink_.guest_error(now, offset, "FLASH_KEYR: wrong key sequence, flash locked until reset");
        return;
    case OPTKEYR: sink_.unmodelled(now, offset, "FLASH option-byte programming not modelled"); return;
    case SR:
        sr_ = kSr.write(sr_, v);
        update_irq();
        return;
    case CR: {
        if (LOCK.on(cr_)) {
            if (!LOCK.on(v)) sink_.guest_error(now, offset, "FLASH_CR written while locked; ignored");
            return;
        }
        const uint32_t options = OPTPG.bit() | OPTER.bit() | OBL_LAUNCH.bit();
        if (v & options) sink_.unmodelled(now, offset, "FLASH option-byte program/erase/launch not modelled; ignored");
        const bool start = STRT.on(v);
        cr_ = kCr.write(cr_, v & ~options) & ~STRT.bit();  // STRT is set below when an erase starts
        if (start) {
            if (PER.on(cr_) || MER.on(cr_)) {
                cr_ |= STRT.bit();
                start_erase(now);
            } else {
                sink_.guest_error(now, offset, "FLASH_CR.STRT without PER or MER; ignored");
            }
        }
        update_irq();
        return;
    }
    case AR: ar_ = kAr.write(ar_, v); return;
    }
    sink_.guest_error(now, offset, "FLASH write of read-only or reserved offset");
}

bool Stm32f0Flash::program(uint32_t offset, unsigned size, uint32_t value, Time now) {
    if (!PG.on(cr_)) {
        sink_.guest_error(now, kBase + offset - kRegBase,
                          "store to flash " + hex(kBase + offset) + " with FLASH_CR.PG = 0; ignored");
        return true;
    }
    // RM0091 3.2.2: only half-words can be programmed; other sizes are a bus error.
    if (size != 2 || (offset & 1u)) {
        sink_.guest_error(now, kBase + offset - kRegBase,
                          "flash programming needs aligned half-word stores; size " + std::to_string(size) + " at " +
                              hex(kBase + offset) + " is a bus error");
        return false;
    }
    if (busy()) {
        sink_.guest_error(now, kBase + offset - kRegBase,
                          "flash store at " + hex(kBase + offset) + " while BSY (the chip would stall the bus); ignored");
        return true;
    }
    uint16_t old = 0;
    array_.load(offset, &old, 2);
    const uint16_t half = static_cast<uint16_t>(value);
    // RM0091 3.2.2: a half-word that is not erased can only be written with 0x0000.
    if (old != kErased16 && half != 0) {
        sr_ |= PGERR.bit();
        sink_.event(now, "flash", "PGERR: " + hex(kBase + offset) + " not erased");
        update_irq();
        return true;
    }
    array_.store(offset, &half, 2);
    begin(now, timing_.program_s, ("program " + hex(kBase + offset)).c_str());
    return true;
}

}  // namespace hil
