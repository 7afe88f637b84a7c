// SPDX-License-Identifier: MIT
// The register-map DSL of the models: a field is a bit position and width with its access
// type and reset value as RM0091's register descriptions give them; a register is its
// offset, name and fields, as data. Bits no field covers are reserved: they read 0 and
// writes to them land nowhere. The models' maps are kept apart from the firmware's
// (firmware/src/regs) and the test images' (tests/firmware/testlib.h) on purpose: three
// independent readings of RM0091 check one another.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hil {

// RM0091 1.1, "List of abbreviations for registers".
enum class Access : uint8_t {
    rw,     // software reads and writes it
    r,      // read-only: a write has no effect
    w,      // write-only: software can only write it, a read returns the reset value
    rc_w1,  // software reads it and clears it by writing 1; writing 0 has no effect
    rc_w0,  // software reads it and clears it by writing 0; writing 1 has no effect
    rc_r,   // software reads it; the read clears it; a write has no effect
    rs,     // software reads it and sets it by writing 1; writing 0 has no effect
    t,      // software reads it and toggles it by writing 1; writing 0 has no effect
};

// A register field: bit position and width, so code names fields, not masks; its access and
// reset value (in the field's own units, not shifted).
struct Field {
    unsigned shift;
    unsigned width = 1;
    Access access = Access::rw;
    uint32_t reset = 0;
    constexpr uint32_t mask() const { return (width >= 32 ? 0xFFFFFFFFu : ((1u << width) - 1u)) << shift; }
    constexpr uint32_t get(uint32_t reg) const { return (reg & mask()) >> shift; }
    constexpr bool on(uint32_t reg) const { return (reg & mask()) != 0; }
    constexpr uint32_t put(uint32_t reg, uint32_t v) const { return (reg & ~mask()) | ((v << shift) & mask()); }
    constexpr uint32_t bit() const { return mask(); }
    constexpr uint32_t reset_bits() const { return (reset << shift) & mask(); }
};

// A register as data: what reset leaves in it, what reads see and what a write does, from
// its fields' access types alone. A model with side effects (a write that starts
// something, a flag hardware sets) keeps them in its own code and uses these for the bits.
struct Reg {
    const char *name;
    uint32_t offset;
    const Field *fields;
    std::size_t count;

    constexpr uint32_t reset() const {
        uint32_t v = 0;
        for (std::size_t i = 0; i < count; ++i) v |= fields[i].reset_bits();
        return v;
    }
    // The bits of fields with access `a`.
    constexpr uint32_t bits(Access a) const {
        uint32_t m = 0;
        for (std::size_t i = 0; i < count; ++i)
            if (fields[i].access == a) m |= fields[i].mask();
        return m;
    }
    // The bits some field covers; the rest are reserved.
    constexpr uint32_t defined() const {
        uint32_t m = 0;
        for (std::size_t i = 0; i < count; ++i) m |= fields[i].mask();
        return m;
    }
    // What software reads of `stored`: reserved bits 0, write-only fields their reset value.
    constexpr uint32_t read(uint32_t stored) const {
        const uint32_t wo = bits(Access::w);
        return (stored & defined() & ~wo) | (reset() & wo);
    }
    // `old` after software writes `v`: rw and w fields take v, r and rc_r keep old, rc_w1 and
    // rc_w0 clear where v has a 1 or a 0, rs sets and t toggles where v has a 1; reserved 0.
    constexpr uint32_t write(uint32_t old, uint32_t v) const {
        const uint32_t take = bits(Access::rw) | bits(Access::w);
        const uint32_t keep = bits(Access::r) | bits(Access::rc_r);
        uint32_t n = (v & take) | (old & keep);
        n |= old & bits(Access::rc_w1) & ~v;
        n |= old & bits(Access::rc_w0) & v;
        n |= (old | v) & bits(Access::rs);
        n |= (old ^ v) & bits(Access::t);
        return n;
    }
    // Reserved bits among `v`'s ones: a write the manual says must keep them at reset value.
    constexpr uint32_t reserved_ones(uint32_t v) const { return v & ~defined(); }
};

// RM0091's FIELDy for y = 0..N-1, a field per pin, line or channel (GPIOx_MODER's MODERy[1:0]):
// N copies of `first`, each `first.width` bits above the one before.
template <std::size_t N>
struct Fields {
    Field at[N];
    constexpr const Field &operator[](std::size_t y) const { return at[y]; }
};
// `reset` is the register's reset value as the manual prints it; each field takes its bits.
template <std::size_t N>
constexpr Fields<N> repeat(Field first, uint32_t reset = 0) {
    Fields<N> f{};
    for (std::size_t y = 0; y < N; ++y) {
        f.at[y] = first;
        f.at[y].shift = first.shift + static_cast<unsigned>(y) * first.width;
        f.at[y].reset = f.at[y].get(reset);
    }
    return f;
}

// reg("CRC_CR", 0x08, kCrFields): a Reg over a constexpr array of fields.
template <std::size_t N>
constexpr Reg reg(const char *name, uint32_t offset, const Field (&fields)[N]) {
    return Reg{name, offset, fields, N};
}
template <std::size_t N>
constexpr Reg reg(const char *name, uint32_t offset, const Fields<N> &fields) {
    return Reg{name, offset, fields.at, N};
}

}  // namespace hil
