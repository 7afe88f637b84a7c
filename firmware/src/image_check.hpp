// SPDX-License-Identifier: MIT
// The image self-check at boot: CRC-32 over the flash image against its trailer
// (link/image_trailer_layout.hpp), in software: the emulator does not model the CRC unit.
#pragma once
#include <stdint.h>

namespace image_check {

enum class Result : uint8_t {
    Ok,
    NoTrailer,    // the trailer's magic is wrong: an image that was never sealed
    BadLength,    // the trailer's length does not reach it from the image start
    CrcMismatch,  // some byte of the image differs from what was sealed
};

// CRC-32/ISO-HDLC (image_trailer_layout.hpp) of n bytes, continuing from `crc` (0 to start).
uint32_t crc32(const uint8_t *data, uint32_t n, uint32_t crc = 0);

// Checks the image this firmware runs from. About 11 instructions a byte: 0.3 ms per
// KiB at 48 MHz.
Result check();

}  // namespace image_check
