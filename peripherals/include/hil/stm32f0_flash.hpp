// SPDX-License-Identifier: MIT
// STM32F0 embedded flash: the interface registers (FLASH_ACR..WRPR, RM0091 3.5),
// half-word programming, page and mass erase with BSY timing (RM0091 3.2.2), and
// the option bytes as read from 0x1FFFF800 (RM0091 4).
#pragma once
#include <functional>

#include "hil/periph.hpp"

namespace hil {

namespace flash {
enum Offset : uint32_t { ACR = 0x00, KEYR = 0x04, OPTKEYR = 0x08, SR = 0x0C, CR = 0x10, AR = 0x14, OBR = 0x1C, WRPR = 0x20 };
// FLASH_ACR (3.5.1), reset 0x30: PRFTBS r
constexpr Field LATENCY{0, 3}, PRFTBE{4, 1, Access::rw, 1}, PRFTBS{5, 1, Access::r, 1};
constexpr Field kAcrFields[] = {LATENCY, PRFTBE, PRFTBS};
constexpr Field kKeyFields[] = {{0, 32, Access::w}};  // FLASH_KEYR, FLASH_OPTKEYR (3.5.2-3): FKEYR, OPTKEYR w
// FLASH_SR (3.5.4), reset 0: BSY r, the error and end flags rc_w1
constexpr Field BSY{0, 1, Access::r}, PGERR{2, 1, Access::rc_w1}, WRPRTERR{4, 1, Access::rc_w1}, EOP{5, 1, Access::rc_w1};
constexpr Field kSrFields[] = {BSY, PGERR, WRPRTERR, EOP};
// FLASH_CR (3.5.5), reset 0x80 (LOCK): STRT and LOCK rs, OPTWRE rc_w0, OBL_LAUNCH rc_w1
constexpr Field PG{0}, PER{1}, MER{2}, OPTPG{4}, OPTER{5}, STRT{6, 1, Access::rs}, LOCK{7, 1, Access::rs, 1},
    OPTWRE{9, 1, Access::rc_w0}, ERRIE{10}, EOPIE{12}, OBL_LAUNCH{13, 1, Access::rc_w1};
constexpr Field kCrFields[] = {PG, PER, MER, OPTPG, OPTER, STRT, LOCK, OPTWRE, ERRIE, EOPIE, OBL_LAUNCH};
// FLASH_AR (3.5.6): FAR[31:0]. RM0091 prints it w; the model reads it back, as it always has.
constexpr Field kArFields[] = {{0, 32}};
// FLASH_OBR (3.5.7), loaded from the option bytes: all r; USER[15:8] is WDG_SW..BOOT_SEL
constexpr Field OPTERR{0, 1, Access::r}, RDPRT{1, 2, Access::r}, USER{8, 8, Access::r}, DATA0{16, 8, Access::r},
    DATA1{24, 8, Access::r};
constexpr Field kObrFields[] = {OPTERR, RDPRT, USER, DATA0, DATA1};
constexpr Field WRP{0, 32, Access::r}, kWrprFields[] = {WRP};  // FLASH_WRPR (3.5.8): WRP[31:0] r
constexpr Reg kAcr = reg("FLASH_ACR", ACR, kAcrFields), kKeyr = reg("FLASH_KEYR", KEYR, kKeyFields),
              kOptkeyr = reg("FLASH_OPTKEYR", OPTKEYR, kKeyFields), kSr = reg("FLASH_SR", SR, kSrFields),
              kCr = reg("FLASH_CR", CR, kCrFields), kAr = reg("FLASH_AR", AR, kArFields),
              kObr = reg("FLASH_OBR", OBR, kObrFields), kWrpr = reg("FLASH_WRPR", WRPR, kWrprFields);
constexpr uint32_t kKey1 = 0x45670123u, kKey2 = 0xCDEF89ABu;  // RM0091 3.5.2 (FLASH_KEYR)
constexpr uint32_t kBase = 0x08000000u;   // main flash
constexpr uint32_t kSize = 128u * 1024u;  // STM32F072RB
constexpr uint32_t kPageSize = 2048u;     // RM0091 3.2.1, table 8: 64 pages of 2 KiB
constexpr uint32_t kOptionBytesBase = 0x1FFFF800u;
constexpr unsigned kOptionWords = 4;      // RDP/USER, DATA0/DATA1, WRP0/WRP1, WRP2/WRP3
}  // namespace flash

// Operation times, STM32F072xB datasheet table 39 (Flash memory characteristics):
// 16-bit programming 40..60 us (typical 53.5), page and mass erase 20..40 ms.
struct FlashTiming {
    double program_s = 53.5e-6;   // [s] one half-word, typical
    double page_erase_s = 40e-3;  // [s] one 2 KiB page, the maximum
    double mass_erase_s = 40e-3;  // [s] the whole array, the maximum
};

// The flash array itself lives with the host (QEMU maps it for the core to read);
// the model reads it and changes it through these two functions (offsets from kBase).
struct FlashArray {
    std::function<bool(uint32_t offset, void *buf, unsigned len)> load;
    std::function<bool(uint32_t offset, const void *buf, unsigned len)> store;
};

class Stm32f0Flash : public TimedBlock {
public:
    Stm32f0Flash(EventSink &sink, Scheduler &sched, IrqFn irq, FlashArray array, FlashTiming timing = {});
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    // Registers only: the array keeps what was programmed across a system reset.
    void reset(Time now) override;
    // A store to main flash (offset from kBase); false is a bus error (HardFault).
    bool program(uint32_t offset, unsigned size, uint32_t value, Time now);
    // Option byte word i (0..3) as the core reads it at kOptionBytesBase + 4 i.
    uint32_t option_word(unsigned i) const { return i < flash::kOptionWords ? kFactoryOptions[i] : 0xFFFFFFFFu; }
    unsigned wait_states() const { return flash::LATENCY.get(acr_); }
    bool busy() const { return flash::BSY.on(sr_); }
    // Fault insertion: an erase started at `now` keeps BSY set at least until the returned
    // time (now: it takes its time from FlashTiming), then ends as usual with EOP.
    std::function<Time(Time)> erase_held_until;

private:
    // Factory option bytes: RDP level 0 (0xAA / 0x55), USER 0xFF, DATA 0xFF, no write protection.
    static constexpr uint32_t kFactoryOptions[flash::kOptionWords] = {0x00FF55AAu, 0x00FF00FFu, 0x00FF00FFu, 0x00FF00FFu};
    void on_event(Time t) override;
    void start_erase(Time now);
    void begin(Time now, double seconds, const char *what);
    void hold_erase(Time now, double seconds);
    void update_irq();

    FlashArray array_;
    FlashTiming timing_;
    uint32_t acr_ = flash::kAcr.reset(), cr_ = flash::kCr.reset(), sr_ = flash::kSr.reset(), ar_ = flash::kAr.reset();
    unsigned key_step_ = 0;
    bool keys_broken_ = false;
};

// Read-only identification: DBGMCU_IDCODE (RM0091 32.9.1), flash size (33.2) and unique ID (33.1).
class Stm32f0Identity {
public:
    static constexpr uint32_t kIdcode = 0x20000448u;  // REV_ID 0x2000, DEV_ID 0x448: STM32F07x
    static constexpr uint16_t kFlashKiB = 128;
    static constexpr uint32_t kUid[3] = {0x0042002Au, 0x3133510Du, 0x20363848u};
};

}  // namespace hil
