// SPDX-License-Identifier: MIT
// Assembling sensor output registers (two's complement, low byte first) into integers.
#pragma once
#include <stdint.h>

namespace sensor_bytes {

inline int16_t le_int16(const uint8_t *bytes) {
    return static_cast<int16_t>(static_cast<uint16_t>(bytes[0] | (bytes[1] << 8)));
}

}  // namespace sensor_bytes
