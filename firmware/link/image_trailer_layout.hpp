// SPDX-License-Identifier: MIT
// The image trailer: the last 12 bytes of the flight image (linker section
// .image_trailer, stm32f072rb.ld), written after linking by cmake/seal_image.py.
// The firmware checks it at boot (image_check.cpp) and the harness before a release
// (harness/src/image_trailer.cpp). Shared by both, like link_protocol.hpp.
#pragma once
#include <stdint.h>

namespace image_trailer {

// All fields little-endian u32, as the core stores them.
struct Trailer {
    uint32_t magic;   // kMagic
    uint32_t length;  // bytes of the image before the trailer, from the first flash byte
    uint32_t crc32;   // CRC-32 of those bytes
};
static_assert(sizeof(Trailer) == 12, "the trailer layout is part of the image format");

constexpr uint32_t kMagic = 0x54524C31u;  // "1LRT" in memory: trailer layout 1

// The CRC is CRC-32/ISO-HDLC (zlib's crc32, IEEE 802.3): reflected polynomial
// 0xEDB88320, initial value and final XOR 0xFFFFFFFF. Check value: CRC of ASCII
// "123456789" = 0xCBF43926.
constexpr uint32_t kCrcPolynomialReflected = 0xEDB88320u;
constexpr uint32_t kCrcCheckValue = 0xCBF43926u;

}  // namespace image_trailer
