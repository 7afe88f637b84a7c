// SPDX-License-Identifier: MIT
// Single-producer single-consumer byte ring shared between one ISR and the main loop.
#pragma once
#include <stdint.h>
#include "cortex_m.hpp"

template <unsigned N>
class SpscRing {
    static_assert(N >= 2 && N <= 32768 && (N & (N - 1)) == 0, "N must be a power of two");

public:
    // Producer side.
    bool push(uint8_t byte) {
        const uint16_t head = head_;
        if (static_cast<uint16_t>(head - tail_) >= N) return false;
        buf_[head & (N - 1)] = byte;
        cortex::compiler_barrier();  // the byte is stored before it is published
        head_ = static_cast<uint16_t>(head + 1u);
        return true;
    }
    // Consumer side.
    bool pop(uint8_t &byte) {
        const uint16_t tail = tail_;
        if (tail == head_) return false;
        byte = buf_[tail & (N - 1)];
        cortex::compiler_barrier();  // the byte is read before its slot is released
        tail_ = static_cast<uint16_t>(tail + 1u);
        return true;
    }
    unsigned used() const { return static_cast<uint16_t>(head_ - tail_); }
    unsigned free_space() const { return N - used(); }
    bool empty() const { return head_ == tail_; }

private:
    uint8_t buf_[N] = {};
    volatile uint16_t head_ = 0;
    volatile uint16_t tail_ = 0;
};
