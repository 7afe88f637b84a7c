// SPDX-License-Identifier: MIT
// The image trailer check (image_trailer.hpp).
#include "image_trailer.hpp"

#include <cstdio>

#include "image_trailer_layout.hpp"

namespace hil {
namespace {

uint32_t le32(const uint8_t *p) {
    return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
           static_cast<uint32_t>(p[3]) << 24;
}

std::string hex32(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}

}  // namespace

uint32_t crc32_iso_hdlc(const uint8_t *data, size_t n) {
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) {
        crc ^= data[i];
        for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

bool check_image_trailer(const FlashImage &image, std::string &why) {
    why.clear();
    const size_t size = image.flash.size();
    constexpr size_t kBytes = sizeof(image_trailer::Trailer);
    if (size < kBytes) {
        why = "image of " + std::to_string(size) + " bytes: too short to end in the " + std::to_string(kBytes) +
              "-byte image trailer";
        return false;
    }
    const size_t at = size - kBytes;
    const uint8_t *t = image.flash.data() + at;
    const uint32_t magic = le32(t), length = le32(t + 4), stored = le32(t + 8);
    const std::string where = " (trailer at " + hex32(kFlashBase + static_cast<uint32_t>(at)) + ")";
    if (magic != image_trailer::kMagic) {
        why = "no image trailer: the last " + std::to_string(kBytes) + " bytes start with " + hex32(magic) + ", not the magic " +
              hex32(image_trailer::kMagic) + where + "; an image not sealed by the firmware build";
        return false;
    }
    if (length != at) {
        why = "image trailer length " + std::to_string(length) + " bytes, but " + std::to_string(at) +
              " bytes precede it" + where;
        return false;
    }
    const uint32_t actual = crc32_iso_hdlc(image.flash.data(), at);
    if (actual != stored) {
        why = "image CRC-32 " + hex32(actual) + " over " + std::to_string(at) + " bytes differs from the trailer's " +
              hex32(stored) + where + ": the image was altered after it was sealed";
        return false;
    }
    return true;
}

}  // namespace hil
