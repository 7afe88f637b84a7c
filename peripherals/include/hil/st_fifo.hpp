// SPDX-License-Identifier: MIT
// The 32-level X/Y/Z output FIFO ST's MEMS sensors share (L3GD20 DocID022116 4.2 and
// 7.16-7.17; LSM303DLHC DocID018771 7.1, FIFO_CTRL_REG_A and FIFO_SRC_REG_A): bypass, FIFO
// and stream modes, the oldest set shown in the output registers, and the FIFO_SRC byte.
// The trigger-driven modes need the interrupt generators; the chips refuse them.
#pragma once
#include <algorithm>
#include <cstdint>

#include "hil/periph.hpp"
#include "hil/st_axis_outputs.hpp"

namespace hil {

class StFifo {
public:
    static constexpr unsigned kSlots = 32;
    // FIFO_SRC (L3GD20 7.17, LSM303DLHC FIFO_SRC_REG_A): WTM[7] OVRN[6] EMPTY[5] FSS[4:0]
    static constexpr Field WTM{7}, OVRN{6}, EMPTY{5}, FSS{0, 5};
    enum class Mode { bypass, fifo, stream };
    struct Sample {
        int16_t axis[3];
    };

    bool active() const { return mode_ != Mode::bypass; }
    // Bypass empties the FIFO (L3GD20 4.2.1); passing through it is also what restarts a FIFO
    // mode that stopped when full, so every change of mode clears the stop.
    void set_mode(Mode mode) {
        if (mode == mode_) return;
        if (mode == Mode::bypass) head_ = count_ = 0;
        stopped_ = false;
        mode_ = mode;
    }
    // False once FIFO mode has filled: it stops collecting (4.2.2) until the mode is set again,
    // even after sets have been read out.
    bool accepting() const { return active() && !stopped_; }
    // A sample set at the ODR; stream mode discards the oldest set when full (4.2.3). The output
    // registers show the oldest set (4.2.6), so a set landing in an empty FIFO appears there.
    void push(const Sample &s, StAxisOutputs &out) {
        if (!accepting()) return;
        const bool overwrite = count_ == kSlots;  // stream only: FIFO mode stopped at the push that filled it
        if (overwrite) {
            head_ = (head_ + 1) % kSlots;
            --count_;
        }
        slots_[(head_ + count_) % kSlots] = s;
        if (++count_ == 1 || overwrite) show_oldest(out);
        if (mode_ == Mode::fifo && count_ == kSlots) stopped_ = true;
    }
    // Reading a set out retires it and brings the next into the output registers (4.2.6).
    void pop(StAxisOutputs &out) {
        if (count_ == 0) return;
        head_ = (head_ + 1) % kSlots;
        if (--count_ > 0) show_oldest(out);
    }
    // Of the samples with indices from..to, the first that can still land in the FIFO: stream
    // mode keeps the newest kSlots; FIFO mode takes the earliest until it stops.
    int64_t first_useful(int64_t from, int64_t to) const {
        return mode_ == Mode::stream ? std::max(from, to - static_cast<int64_t>(kSlots) + 1) : from;
    }
    unsigned count() const { return count_; }
    bool empty() const { return count_ == 0; }
    bool full() const { return count_ == kSlots; }
    // FSS counts the unread sets; five bits cannot hold 32, so a full FIFO reads FSS 31 with
    // OVRN ("completely filled") set. The watermark rule differs by chip, so it is passed in.
    uint8_t src(bool watermark) const {
        uint32_t v = WTM.put(0, watermark ? 1 : 0);
        v = OVRN.put(v, full() ? 1 : 0);
        v = EMPTY.put(v, empty() ? 1 : 0);
        return static_cast<uint8_t>(FSS.put(v, std::min(count_, kSlots - 1)));
    }
    void clear() { *this = StFifo(); }

private:
    void show_oldest(StAxisOutputs &out) const {
        for (int a = 0; a < 3; ++a) out.set(a, slots_[head_].axis[a]);
    }

    Sample slots_[kSlots] = {};
    unsigned head_ = 0;
    unsigned count_ = 0;
    Mode mode_ = Mode::bypass;
    bool stopped_ = false;
};

}  // namespace hil
