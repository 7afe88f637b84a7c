// SPDX-License-Identifier: MIT
// hilbench link protocol v1: framing, CRC and message layouts shared by the
// flight firmware and the harness (one implementation, spec in firmware/LINK.md).
// Freestanding C++17: no heap, no exceptions, no library beyond <stdint.h>/<string.h>.
#pragma once
#include <stdint.h>
#include <string.h>

namespace hlink {

constexpr uint8_t kProtocolVersion = 2;  // 2: observer parameters and estimate
constexpr uint8_t kStartOfFrame = 0xA5;
constexpr uint8_t kMaxPayload = 64;
// SOF, TYPE, LEN, payload, CRC16 (little-endian)
constexpr unsigned kOverhead = 5;

enum class MsgType : uint8_t {
    // host -> firmware
    SetReference = 0x01,  // f32 reference angle [rad]
    SetMode = 0x02,       // u8 Mode, u8 observer_on (0/1)
    Arm = 0x03,           // u8 1 = arm, 0 = disarm
    SetParam = 0x04,      // u8 ParamId, f32 value (SI units, see ParamId)
    // firmware -> host
    Boot = 0x80,          // u8 protocol version, u8 fault flags, u16 firmware version
    Telemetry = 0x81,     // struct Telemetry
};

// Identify: open-loop excitation u(t) for system identification (Fig. 1), no feedback.
enum class Mode : uint8_t { MotorsOff = 0, PD = 1, CNF = 2, Identify = 3 };

// Run-time parameters settable over the link. Units are in the name.
enum class ParamId : uint8_t {
    Kp = 0,          // [1/rad] proportional gain on e = r - y
    KdPD = 1,        // [s/rad] PD derivative gain on the gyro rate
    KduCNF = 2,      // [s/rad] CNF undamped derivative gain
    KddCNF = 3,      // [s/rad] CNF added (damped) derivative gain
    BetaCNF = 4,     // [1/rad] CNF switching sharpness
    GammaCNF = 5,    // [rad] CNF switching error
    FilterP = 6,     // [-] complementary filter coefficient p in (0, 1)
    Hover = 7,       // [-] collective command vz in [0, 1]
    ObserverHz = 8,  // [Hz] bandwidth omega_Q of the observer's Q filter
    ModelB0 = 9,     // [rad/s] rate model (7) numerator b0
    ModelA1 = 10,    // [-] rate model (7) a1
    ModelA0 = 11,    // [-] rate model (7) a0
    IdentAmplitude = 12,  // [-] excitation amplitude in u units
    IdentUnit = 13,       // [s] duration of one unit of the excitation sequence
    IdentSequence = 14,   // [-] 0: 3-2-1-1, 1: doublet, 2: PRBS (7-bit)
    LinkTimeout = 15,     // [s] no valid frame for this long holds the motors safe; 0: off
    Count
};

// Fault flags carried in Boot and Telemetry.
enum Fault : uint8_t {
    FaultGyroId = 1u << 0,
    FaultAccelId = 1u << 1,
    FaultI2C = 1u << 2,
    FaultOverrun = 1u << 3,
    FaultLinkRx = 1u << 4,
    FaultClock = 1u << 5,       // in Boot: PLL/48 MHz set-up failed, running on HSI, motors not driven
    FaultLinkSilent = 1u << 5,  // in Telemetry: no valid frame for LinkTimeout; motors safe
    FaultCrashReset = 1u << 6,  // Boot only: the previous reset came from the fault handler
    FaultSensorValue = 1u << 7, // Telemetry: gyro stuck (identical samples) or out of range; motors safe
};

#pragma pack(push, 1)
struct Telemetry {
    uint32_t loop_count;
    float reference_rad;
    float angle_rad;      // complementary-filter estimate y
    float rate_rad_s;     // gyro rate yd, bias removed
    float command;        // normalised differential command u
    uint8_t mode;
    uint8_t faults;
    uint16_t overruns;    // periods whose work did not finish in time
    float disturbance;    // observer estimate dhat (normalised command units; 0 when off)
};
#pragma pack(pop)
static_assert(sizeof(Telemetry) == 28, "telemetry layout is part of the protocol");

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no xorout.
inline uint16_t crc16(const uint8_t *data, unsigned n, uint16_t crc = 0xFFFF) {
    for (unsigned i = 0; i < n; ++i) {
        crc ^= static_cast<uint16_t>(data[i] << 8);
        for (int b = 0; b < 8; ++b)
            crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x1021) : static_cast<uint16_t>(crc << 1);
    }
    return crc;
}

// Writes one frame into out (capacity >= len + kOverhead); returns its length.
inline unsigned encode(MsgType type, const void *payload, uint8_t len, uint8_t *out) {
    if (len > kMaxPayload) return 0;
    out[0] = kStartOfFrame;
    out[1] = static_cast<uint8_t>(type);
    out[2] = len;
    if (len) memcpy(out + 3, payload, len);
    const uint16_t crc = crc16(out + 1, 2u + len);
    out[3 + len] = static_cast<uint8_t>(crc & 0xFF);
    out[4 + len] = static_cast<uint8_t>(crc >> 8);
    return kOverhead + len;
}

struct Frame {
    MsgType type;
    uint8_t len;
    uint8_t payload[kMaxPayload];
};

// Byte-at-a-time parser. Malformed frames (bad length, bad CRC) are dropped
// and counted; parsing resynchronises on the next start-of-frame byte.
class Parser {
public:
    // Returns true when `frame` holds a complete, CRC-checked frame.
    bool feed(uint8_t byte, Frame &frame) {
        switch (state_) {
        case State::Sof:
            if (byte == kStartOfFrame) state_ = State::Type;
            return false;
        case State::Type:
            buf_[0] = byte;
            state_ = State::Len;
            return false;
        case State::Len:
            if (byte > kMaxPayload) { ++dropped_; state_ = State::Sof; return false; }
            buf_[1] = byte;
            got_ = 0;
            state_ = byte ? State::Payload : State::CrcLo;
            return false;
        case State::Payload:
            buf_[2 + got_++] = byte;
            if (got_ == buf_[1]) state_ = State::CrcLo;
            return false;
        case State::CrcLo:
            crc_lo_ = byte;
            state_ = State::CrcHi;
            return false;
        case State::CrcHi: {
            state_ = State::Sof;
            const uint16_t want = crc16(buf_, 2u + buf_[1]);
            if (want != static_cast<uint16_t>(crc_lo_ | (byte << 8))) { ++dropped_; return false; }
            frame.type = static_cast<MsgType>(buf_[0]);
            frame.len = buf_[1];
            memcpy(frame.payload, buf_ + 2, frame.len);
            ++accepted_;
            return true;
        }
        }
        return false;
    }
    uint32_t dropped() const { return dropped_; }
    uint32_t accepted() const { return accepted_; }

private:
    enum class State : uint8_t { Sof, Type, Len, Payload, CrcLo, CrcHi };
    State state_ = State::Sof;
    uint8_t buf_[2 + kMaxPayload] = {};
    uint8_t got_ = 0;
    uint8_t crc_lo_ = 0;
    uint32_t dropped_ = 0;
    uint32_t accepted_ = 0;
};

}  // namespace hlink
