// SPDX-License-Identifier: MIT
// The image self-check: the trailer the build wrote after the image (stm32f072rb.ld
// section .image_trailer, cmake/seal_image.py) against a CRC-32 of the flash contents.
#include "image_check.hpp"

#include "image_trailer_layout.hpp"

extern "C" {
extern const uint8_t __image_start[];  // stm32f072rb.ld: the first flash byte of the image
}

namespace image_check {
namespace {

// The trailer as linked: a placeholder with the magic, sealed after linking.
__attribute__((section(".image_trailer"), used)) const image_trailer::Trailer g_trailer_placeholder = {
    image_trailer::kMagic, 0u, 0u};
// Read through a volatile view, so that its fields come from flash and are never folded
// from the placeholder's initialiser.
const volatile image_trailer::Trailer &g_trailer = g_trailer_placeholder;

struct CrcTable {
    uint32_t entry[256];
};

// One table entry per byte value (1 KiB of flash), built by the compiler.
constexpr CrcTable make_crc_table() {
    CrcTable t{};
    for (uint32_t byte = 0; byte < 256u; ++byte) {
        uint32_t c = byte;
        for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? (c >> 1) ^ image_trailer::kCrcPolynomialReflected : c >> 1;
        t.entry[byte] = c;
    }
    return t;
}
constexpr CrcTable kCrcTable = make_crc_table();

}  // namespace

uint32_t crc32(const uint8_t *data, uint32_t n, uint32_t crc) {
    crc = ~crc;
    for (uint32_t i = 0; i < n; ++i) crc = kCrcTable.entry[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
    return ~crc;
}

Result check() {
    if (g_trailer.magic != image_trailer::kMagic) return Result::NoTrailer;
    const uintptr_t start = reinterpret_cast<uintptr_t>(__image_start);
    const uintptr_t trailer = reinterpret_cast<uintptr_t>(&g_trailer);
    const uint32_t length = g_trailer.length;
    if (trailer < start || length != trailer - start) return Result::BadLength;
    // The table is part of the image it checks: a flipped bit in it changes the result.
    return crc32(__image_start, length) == g_trailer.crc32 ? Result::Ok : Result::CrcMismatch;
}

}  // namespace image_check
