// SPDX-License-Identifier: MIT
// RC receiver frames (rc_frames.hpp).
#include "hil/rc_frames.hpp"

#include <cmath>

namespace hil::rc {

namespace {
constexpr unsigned kBitsPerChannel = 11;
constexpr uint16_t kValueMask = 0x7FF;
constexpr double kUsAtZero = 880.0, kUsPerValue = 0.625;
}  // namespace

uint16_t value_from_us(double us) {
    const double v = std::round((us - kUsAtZero) / kUsPerValue);
    return static_cast<uint16_t>(v < 0 ? 0 : v > kValueMask ? kValueMask : v);
}

double us_from_value(uint16_t v) { return kUsAtZero + kUsPerValue * (v & kValueMask); }

std::array<uint8_t, 22> pack_channels(const Channels &ch) {
    std::array<uint8_t, 22> out{};
    for (unsigned c = 0; c < kChannels; ++c)
        for (unsigned b = 0; b < kBitsPerChannel; ++b) {
            const unsigned bit = c * kBitsPerChannel + b;
            if ((ch[c] >> b) & 1u) out[bit / 8] = static_cast<uint8_t>(out[bit / 8] | (1u << (bit % 8)));
        }
    return out;
}

Channels unpack_channels(const uint8_t *bytes) {
    Channels ch{};
    for (unsigned c = 0; c < kChannels; ++c)
        for (unsigned b = 0; b < kBitsPerChannel; ++b) {
            const unsigned bit = c * kBitsPerChannel + b;
            ch[c] = static_cast<uint16_t>(ch[c] | (((bytes[bit / 8] >> (bit % 8)) & 1u) << b));
        }
    return ch;
}

std::array<uint8_t, kSbusFrameBytes> sbus_frame(const Channels &ch, uint8_t flags) {
    std::array<uint8_t, kSbusFrameBytes> f{};
    f[0] = kSbusHeader;
    const auto packed = pack_channels(ch);
    for (size_t i = 0; i < packed.size(); ++i) f[1 + i] = packed[i];
    f[23] = flags;
    f[24] = kSbusFooter;
    return f;
}

uint8_t crc8_d5(const uint8_t *bytes, size_t n) {
    uint8_t crc = 0;
    for (size_t i = 0; i < n; ++i) {
        crc ^= bytes[i];
        for (int b = 0; b < 8; ++b) crc = static_cast<uint8_t>((crc & 0x80) ? (crc << 1) ^ 0xD5 : crc << 1);
    }
    return crc;
}

std::array<uint8_t, kCrsfFrameBytes> crsf_rc_frame(const Channels &ch) {
    std::array<uint8_t, kCrsfFrameBytes> f{};
    f[0] = kCrsfAddress;
    f[1] = kCrsfFrameBytes - 2;  // type + payload + CRC
    f[2] = kCrsfRcChannels;
    const auto packed = pack_channels(ch);
    for (size_t i = 0; i < packed.size(); ++i) f[3 + i] = packed[i];
    f[25] = crc8_d5(&f[2], 1 + packed.size());
    return f;
}

}  // namespace hil::rc
