// SPDX-License-Identifier: MIT
// STM32F0 embedded flash interface registers (FLASH_ACR..WRPR), RM0091 section 3.5.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace flash {
enum Offset : uint32_t { ACR = 0x00, KEYR = 0x04, OPTKEYR = 0x08, SR = 0x0C, CR = 0x10, AR = 0x14, OBR = 0x1C, WRPR = 0x20 };
constexpr Field LATENCY{0, 3}, PRFTBE{4}, PRFTBS{5};
constexpr Field BSY{0}, PGERR{2}, WRPRTERR{4}, EOP{5};
constexpr Field PG{0}, PER{1}, MER{2}, OPTPG{4}, OPTER{5}, STRT{6}, LOCK{7}, OPTWRE{9}, ERRIE{10}, EOPIE{12}, OBL_LAUNCH{13};
constexpr uint32_t kKey1 = 0x45670123u, kKey2 = 0xCDEF89ABu;  // RM0091 3.5.2 (FLASH_KEYR)
}  // namespace flash

class Stm32f0Flash : public BusBlock {
public:
    explicit Stm32f0Flash(EventSink &sink) : sink_(sink) { reset(0); }
    const char *name() const override { return "FLASH"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    unsigned wait_states() const { return flash::LATENCY.get(acr_); }

private:
    EventSink &sink_;
    uint32_t acr_ = 0, cr_ = 0, sr_ = 0, ar_ = 0;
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
