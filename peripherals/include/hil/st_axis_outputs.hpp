// SPDX-License-Identifier: MIT
// The output block ST's MEMS sensors share (L3GD20 7.9-7.15, LSM303DLHC 7.1.9-7.1.15):
// three 16-bit axes as L/H byte pairs (BLE swaps them), STATUS with per-axis
// data-ready and overrun bits, and block data update (BDU) holding the outputs
// while an axis has been half read.
#pragma once
#include <cstdint>

namespace hil {

class StAxisOutputs {
public:
    static constexpr uint8_t kZyxor = 0x80, kZyxda = 0x08;

    // BDU: no new sample while any axis has its first byte read but not its second.
    bool held() const { return partial_[0] || partial_[1] || partial_[2]; }
    bool unread() const { return (status_ & kZyxda) != 0; }
    void set(int axis, int16_t value) { out_[axis] = value; }
    // A new sample for the axes in `fresh` (bit per axis); overrun if the previous was not read.
    void publish(uint8_t fresh, bool overrun) {
        if (overrun) status_ |= static_cast<uint8_t>(kZyxor | (fresh << 4));
        status_ |= static_cast<uint8_t>(kZyxda | fresh);
    }
    uint8_t status() const { return status_; }
    // Byte `index` (0..5 = X_L, X_H, Y_L, Y_H, Z_L, Z_H) of the output registers.
    uint8_t read(unsigned index, bool big_endian) {
        const unsigned axis = index / 2;
        const bool second = (index & 1u) != 0;
        const uint16_t v = static_cast<uint16_t>(out_[axis]);
        if (!second) {
            partial_[axis] = true;
        } else {  // the second byte completes the axis: it is no longer new
            partial_[axis] = false;
            status_ &= static_cast<uint8_t>(~(1u << axis) & ~(0x10u << axis));
            if (!(status_ & 0x07)) status_ &= static_cast<uint8_t>(~kZyxda);
            if (!(status_ & 0x70)) status_ &= static_cast<uint8_t>(~kZyxor);
        }
        return static_cast<uint8_t>((second != big_endian) ? v >> 8 : v & 0xFF);
    }
    void clear() { *this = StAxisOutputs(); }

private:
    int16_t out_[3] = {0, 0, 0};
    uint8_t status_ = 0;
    bool partial_[3] = {false, false, false};
};

}  // namespace hil
