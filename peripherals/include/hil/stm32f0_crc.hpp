// SPDX-License-Identifier: MIT
// STM32F0 cyclic redundancy check calculation unit (CRC), RM0091 section 7.
#pragma once
#include "hil/periph.hpp"

namespace hil {

namespace crc {
constexpr uint32_t kBase = 0x40023000u;  // RM0091 2.2.2, AHB1
// Register offsets (7.4).
enum Offset : uint32_t { DR = 0x00, IDR = 0x04, CR = 0x08, INIT = 0x10, POL = 0x14 };
// CRC_CR (7.4.3), reset 0: RESET[0] rs (cleared by hardware at once), POLYSIZE[4:3],
// REV_IN[6:5], REV_OUT[7] rw. POLYSIZE and POL are the programmable-polynomial feature of
// the STM32F07x and STM32F09x only; the F072 modelled here has them.
constexpr Field RESET{0, 1, Access::rs}, POLYSIZE{3, 2}, REV_IN{5, 2}, REV_OUT{7};
enum PolySize : uint32_t { kPoly32 = 0, kPoly16 = 1, kPoly8 = 2, kPoly7 = 3 };
enum ReverseIn : uint32_t { kRevNone = 0, kRevByte = 1, kRevHalfWord = 2, kRevWord = 3 };
// Reset values (7.4.1-7.4.6): DR and INIT 0xFFFFFFFF, POL the CRC-32 (Ethernet) polynomial;
// IDR is an 8-bit register on the F0 (7.4.2).
constexpr Field DR_ALL{0, 32, Access::rw, 0xFFFFFFFFu}, IDR_ALL{0, 8}, INIT_ALL{0, 32, Access::rw, 0xFFFFFFFFu},
    POL_ALL{0, 32, Access::rw, 0x04C11DB7u};
constexpr Field kDrFields[] = {DR_ALL}, kIdrFields[] = {IDR_ALL}, kCrFields[] = {RESET, POLYSIZE, REV_IN, REV_OUT},
                kInitFields[] = {INIT_ALL}, kPolFields[] = {POL_ALL};
constexpr Reg kDr = reg("CRC_DR", DR, kDrFields), kIdr = reg("CRC_IDR", IDR, kIdrFields), kCr = reg("CRC_CR", CR, kCrFields),
              kInit = reg("CRC_INIT", INIT, kInitFields), kPol = reg("CRC_POL", POL, kPolFields);
}  // namespace crc

class Stm32f0Crc : public BusBlock {
public:
    explicit Stm32f0Crc(EventSink &sink);
    const char *name() const override { return "CRC"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    // A write to DR of 1, 2 or 4 bytes feeds that many bytes (7.3: the data size follows
    // the access); the value comes in its byte lanes, the other lanes zero.
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // The CRC width POLYSIZE selects: 32, 16, 8 or 7 bits.
    unsigned width() const;

private:
    void feed(uint32_t data, unsigned bits);

    EventSink &sink_;
    uint32_t crc_ = crc::kDr.reset();  // the calculator's register, width() bits of it in use
    uint32_t idr_ = crc::kIdr.reset(), cr_ = crc::kCr.reset(), init_ = crc::kInit.reset(), pol_ = crc::kPol.reset();
};

}  // namespace hil
