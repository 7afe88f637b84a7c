// SPDX-License-Identifier: MIT
// RC receiver outputs as their public definitions give them, for the bench's RC inputs
// (a case's `inputs: - {rc: ...}`): SBUS frames (25 bytes: 0x0F, 16 channels of 11 bits
// packed LSB first, a flags byte with channels 17/18, frame lost and failsafe, 0x00; sent
// at 100000 baud, 8E2, on an inverted line), CRSF RC-channels frames (0xC8, length 24,
// type 0x16, the same 22 bytes of packed channels, a CRC-8 with polynomial 0xD5 over type
// and payload; 420000 baud 8N1), and the channel values in microseconds both map to.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

namespace hil::rc {

constexpr unsigned kChannels = 16;  // SBUS and CRSF: 16 proportional channels
using Channels = std::array<uint16_t, kChannels>;

constexpr double kSbusBaud = 100000;
constexpr unsigned kSbusFrameBytes = 25;
constexpr uint8_t kSbusHeader = 0x0F, kSbusFooter = 0x00;
// The flags byte (byte 23).
constexpr uint8_t kSbusCh17 = 0x01, kSbusCh18 = 0x02, kSbusFrameLost = 0x04, kSbusFailsafe = 0x08;

constexpr double kCrsfBaud = 420000;
constexpr unsigned kCrsfFrameBytes = 26;  // address, length, type, 22 payload bytes, CRC
constexpr uint8_t kCrsfAddress = 0xC8;    // flight controller
constexpr uint8_t kCrsfRcChannels = 0x16; // RC_CHANNELS_PACKED

// A channel's value in microseconds and the 11-bit value SBUS and CRSF carry: 172 <-> 988 us,
// 992 <-> 1500 us, 1811 <-> 2012 us, i.e. us = 880 + 0.625 v (v 0..2047: 880 .. 2159.4 us).
constexpr double kMinUs = 880.0, kMaxUs = 2159.0;
uint16_t value_from_us(double us);  // rounded to the nearest value, held to 0..2047
double us_from_value(uint16_t v);

// The 22 bytes of 16 channels, 11 bits each, channel 1's bit 0 first (LSB first).
std::array<uint8_t, 22> pack_channels(const Channels &ch);
Channels unpack_channels(const uint8_t *bytes22);

std::array<uint8_t, kSbusFrameBytes> sbus_frame(const Channels &ch, uint8_t flags);

// CRC-8, polynomial x^8 + x^7 + x^6 + x^4 + x^2 + 1 (0xD5), initial value 0, MSB first
// (CRC-8/DVB-S2: "123456789" gives 0xBC).
uint8_t crc8_d5(const uint8_t *bytes, size_t n);
std::array<uint8_t, kCrsfFrameBytes> crsf_rc_frame(const Channels &ch);

}  // namespace hil::rc
