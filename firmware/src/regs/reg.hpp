// SPDX-License-Identifier: MIT
// Typed memory-mapped register access: bits are tagged with their register, so a
// bit of one register cannot be written into another (the modm habit, style.md).
// Kept apart from the chip models' maps (peripherals/) on purpose: each is written from
// RM0091 on its own, so a misread in one shows as a failing run against the other.
#pragma once
#include <stdint.h>

namespace reg {

// A value of register R's bits. R is an empty tag type naming one register.
template <typename R>
class Bits {
public:
    constexpr Bits() = default;
    constexpr explicit Bits(uint32_t raw) : raw_(raw) {}
    constexpr uint32_t raw() const { return raw_; }
    constexpr Bits operator|(Bits o) const { return Bits(raw_ | o.raw_); }
    constexpr Bits operator&(Bits o) const { return Bits(raw_ & o.raw_); }
    constexpr Bits operator~() const { return Bits(~raw_); }
    constexpr bool any(Bits o) const { return (raw_ & o.raw_) != 0u; }
    constexpr bool all(Bits o) const { return (raw_ & o.raw_) == o.raw_; }
    constexpr bool operator==(Bits o) const { return raw_ == o.raw_; }
    constexpr bool operator!=(Bits o) const { return raw_ != o.raw_; }

private:
    uint32_t raw_ = 0;
};

// One named bit of register R at position pos.
template <typename R>
constexpr Bits<R> bit(unsigned pos) {
    return Bits<R>(1u << pos);
}

// A named multi-bit field of register R at [Pos + Width - 1 : Pos].
template <typename R, unsigned Pos, unsigned Width>
struct Field {
    static_assert(Width >= 1 && Pos + Width <= 32, "field outside a 32-bit register");
    static constexpr uint32_t kMax = (Width == 32) ? 0xFFFFFFFFu : ((1u << Width) - 1u);
    static constexpr Bits<R> mask{kMax << Pos};
    // Values wider than the field are truncated to it; constant uses are checked
    // by static_assert at the point of use.
    static constexpr Bits<R> of(uint32_t value) { return Bits<R>((value & kMax) << Pos); }
    static constexpr uint32_t get(Bits<R> bits) { return (bits.raw() >> Pos) & kMax; }
};

// A field repeated once per index (GPIO pins): field i sits at i * Width.
template <typename R, unsigned Width, unsigned Count>
struct IndexedField {
    static_assert(Width * Count <= 32, "indexed field outside a 32-bit register");
    static constexpr uint32_t kMax = (1u << Width) - 1u;
    static constexpr Bits<R> mask(unsigned index) { return Bits<R>(kMax << (index * Width)); }
    static constexpr Bits<R> of(unsigned index, uint32_t value) {
        return Bits<R>((value & kMax) << (index * Width));
    }
};

// One 32-bit register. Every access is a single 32-bit load or store.
template <typename R>
struct Reg {
    volatile uint32_t raw;

    Bits<R> read() const { return Bits<R>(raw); }
    void write(Bits<R> value) { raw = value.raw(); }
    // Read-modify-write helpers: not atomic, only for registers that no ISR touches
    // concurrently (or inside a critical section).
    void set(Bits<R> bits) { raw = raw | bits.raw(); }
    void clear(Bits<R> bits) { raw = raw & ~bits.raw(); }
    void modify(Bits<R> clear_mask, Bits<R> set_bits) {
        raw = (raw & ~clear_mask.raw()) | set_bits.raw();
    }
};

// A data register accessed by bytes (SPI DR with frames of up to 8 bits, RM0091 §28.5.9:
// a wider access packs two frames): every access is one 8-bit load or store of its low
// byte, and the slot keeps the 32-bit layout.
template <typename R>
struct ByteReg {
    volatile uint8_t raw;
    uint8_t upper_bytes_[3];

    uint8_t read() const { return raw; }
    void write(uint8_t value) { raw = value; }
};

// A register the firmware never touches but whose slot keeps the layout visible.
struct Unused {
    volatile uint32_t raw;
};

}  // namespace reg
