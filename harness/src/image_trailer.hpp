// SPDX-License-Identifier: MIT
// The release gate's check of an image's trailer (firmware/link/image_trailer_layout.hpp): the
// last 12 bytes of the flash contents hold a magic, the length before them and its
// CRC-32, as the firmware build wrote them and the firmware checks at boot.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "image.hpp"

namespace hil {

// CRC-32/ISO-HDLC (zlib's crc32): written here bit by bit, apart from the firmware's
// table-driven one, so that the gate does not share the firmware's mistakes.
uint32_t crc32_iso_hdlc(const uint8_t *data, size_t n);

// True if the image ends in a trailer that matches it; otherwise false, and `why` says
// what is wrong (no trailer, a length that does not reach it, a CRC that differs) with
// the offsets and values involved.
bool check_image_trailer(const FlashImage &image, std::string &why);

}  // namespace hil
