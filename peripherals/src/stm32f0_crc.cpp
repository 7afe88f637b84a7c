// SPDX-License-Identifier: MIT
// STM32F0 CRC calculation unit: a bit-serial CRC over what is written to DR
// (8, 16 or 32 bits, most significant bit first), programmable polynomial of
// 7, 8, 16 or 32 bits, initial value, input bit reversal by byte, half-word or
// word, output bit reversal, and the independent data register. RM0091 section 7
// (7.3 functional description, 7.4 registers).
#include "hil/stm32f0_crc.hpp"

#include <cstdio>

namespace hil {
using namespace crc;

namespace {
// Each group of `unit` bits of a `bits`-wide value bit-reversed in place (7.3: 0x1A2B3C4D is
// processed as 0x58D43CB2 by byte, 0xD458B23C by half-word, 0xB23CD458 by word).
uint32_t reverse_groups(uint32_t v, unsigned bits, unsigned unit) {
    uint32_t r = 0;
    for (unsigned at = 0; at < bits; at += unit) r |= reverse_bits((v >> at) & low_mask(unit), unit) << at;
    return r;
}
}  // namespace

Stm32f0Crc::Stm32f0Crc(EventSink &sink) : sink_(sink) { reset(0); }

void Stm32f0Crc::reset(Time) {
    crc_ = kDr.reset();
    idr_ = kIdr.reset();
    cr_ = kCr.reset();
    init_ = kInit.reset();
    pol_ = kPol.reset();
}

unsigned Stm32f0Crc::width() const {
    static const unsigned widths[4] = {32, 16, 8, 7};
    return widths[POLYSIZE.get(cr_)];
}

// The calculator as a shift register of width() bits fed MSB first (RM0091 7.3; AN4187 fig. 3):
// the register's top bit XOR the input bit decides whether the polynomial is added after the shift.
void Stm32f0Crc::feed(uint32_t data, unsigned bits) {
    // 7.3 and ST's CRC_Data_Reversing example: a write narrower than the reversal unit is
    // reversed on the bits written only (a byte written with REV_IN = word is reversed as a byte).
    static const unsigned units[4] = {0, 8, 16, 32};
    const unsigned unit = units[REV_IN.get(cr_)];
    if (unit) data = reverse_groups(data, bits, unit < bits ? unit : bits);
    const unsigned n = width();
    const uint32_t mask = low_mask(n), top = 1u << (n - 1), poly = pol_ & mask;
    uint32_t c = crc_ & mask;
    for (unsigned i = bits; i-- > 0;) {
        const bool feedback = ((c & top) != 0) != (((data >> i) & 1u) != 0);
        c = (c << 1) & mask;
        if (feedback) c ^= poly;
    }
    crc_ = c;
}

uint32_t Stm32f0Crc::read(uint32_t offset, unsigned, Time now) {
    switch (offset) {
    case DR: {
        // 7.3: a CRC narrower than 32 bits is read from the least significant bits of DR.
        const unsigned n = width();
        const uint32_t c = crc_ & low_mask(n);
        return REV_OUT.on(cr_) ? reverse_bits(c, n) : c;
    }
    case IDR: return kIdr.read(idr_);
    case CR: return kCr.read(cr_);  // RESET is never stored: hardware clears it at once (7.4.3)
    case INIT: return init_;
    case POL: return pol_;
    default: break;
    }
    sink_.guest_error(now, offset, "CRC read of reserved offset");
    return 0;
}

void Stm32f0Crc::write(uint32_t offset, unsigned size, uint32_t v, Time now) {
    switch (offset) {
    case DR: {
        // The chip's bus puts a narrow write in its byte lanes with the others zero: folding the
        // lanes recovers the data whichever lane it came in.
        const unsigned bits = 8 * size;
        const uint32_t data = size == 4 ? v : size == 2 ? ((v | (v >> 16)) & 0xFFFFu) : ((v | (v >> 8) | (v >> 16) | (v >> 24)) & 0xFFu);
        feed(data, bits);
        return;
    }
    case IDR: idr_ = kIdr.write(idr_, v); return;
    case CR:
        cr_ = kCr.write(cr_, v) & ~RESET.bit();
        if (RESET.on(v)) crc_ = init_;  // 7.4.3: RESET loads DR with the INIT value
        return;
    case INIT:
        init_ = v;
        crc_ = init_;  // 7.3: DR is initialised on a CRC_INIT write
        return;
    case POL:
        if (!(v & 1u)) {  // 7.3: even polynomials are not supported
            char b[96];
            std::snprintf(b, sizeof b, "CRC_POL = 0x%08X: even polynomials are not supported (RM0091 7.3)", v);
            sink_.guest_error(now, offset, b);
        }
        pol_ = v;
        return;
    default: break;
    }
    sink_.guest_error(now, offset, "CRC write of reserved offset");
}

}  // namespace hil
