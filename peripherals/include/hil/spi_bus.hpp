// SPDX-License-Identifier: MIT
// A device on an SPI bus as the controller sees it: a chip select, and frames
// exchanged full duplex, bit by bit, in the order they cross the wire.
#pragma once
#include <cstdint>

#include "hil/periph.hpp"

namespace hil {

class SpiTarget {
public:
    virtual ~SpiTarget() = default;
    // Its chip select fell (selected) or rose (the transaction ends).
    virtual void select(Time t) = 0;
    virtual void deselect(Time t) = 0;
    // One frame of `bits` bits while selected, ending at t: bit bits-1 of mosi is the first on
    // the wire. Returns what the device drove on MISO in the same order (1 where it does not
    // drive). mode: CPOL * 2 + CPHA of the clock the controller made.
    virtual uint32_t exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) = 0;
};

}  // namespace hil
