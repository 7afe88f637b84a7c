// SPDX-License-Identifier: MIT
// The parameter page: every hlink parameter with a layout version, a save counter and
// a CRC, as stored in the last 2 KiB flash page. Pure C++ (host-testable): it builds
// and checks the page image; flash_page.cpp writes it.
//
// Layout (little-endian, half-word multiple; offsets in bytes):
//   0  u32 magic 'HPS1'      4  u16 layout version    6  u16 parameter count
//   8  u32 save sequence     12 f32 values[count]     12 + 4 count: u16 CRC-16/CCITT-FALSE
//   over bytes [0, 12 + 4 count).
#pragma once
#include <stdint.h>

#include "link_protocol.hpp"

namespace param_store {

constexpr uint32_t kMagic = 0x31535048u;  // "HPS1" in memory order
constexpr uint16_t kLayoutVersion = 1;     // bump when a parameter is added, removed or reordered
constexpr unsigned kHeaderBytes = hlink::kParamValuesOffset;
constexpr unsigned kImageBytes = kHeaderBytes + 4 * hlink::kParamCount + 2;
static_assert(kImageBytes % 2 == 0, "flash programs half-words");

// Writes the page image of `values` (ParamId order) with save counter `sequence`.
void encode(const float values[hlink::kParamCount], uint32_t sequence, uint8_t out[kImageBytes]);

// Reads a page image. Stored: `values` and `sequence` are filled. Any other result
// leaves them untouched: the caller keeps its defaults.
hlink::ParamSource decode(const uint8_t *page, unsigned page_bytes, float values[hlink::kParamCount],
                          uint32_t &sequence);

}  // namespace param_store
