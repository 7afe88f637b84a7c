// SPDX-License-Identifier: MIT
// hilbench link protocol v3: framing, CRC and message layouts shared by the
// flight firmware and the harness (one implementation, spec in firmware/LINK.md).
// Freestanding C++17: no heap, no exceptions, no library beyond <stdint.h>/<string.h>.
#pragma once
#include <stdint.h>
#include <string.h>

#include "params.hpp"

namespace hlink {

constexpr uint8_t kProtocolVersion = 3;  // 3: u16 faults, parameter store, fault report, timing
constexpr uint8_t kStartOfFrame = 0xA5;
constexpr uint8_t kMaxPayload = 64;
// SOF, TYPE, LEN, payload, CRC16 (little-endian)
constexpr unsigned kOverhead = 5;

enum class MsgType : uint8_t {
    // host -> firmware
    SetReference = 0x01,  // f32 reference angle [rad]
    SetMode = 0x02,       // u8 Mode, u8 observer_on (0/1)
    Arm = 0x03,           // u8 1 = arm, 0 = disarm
    SetParam = 0x04,      // u8 ParamId, f32 value (SI units, see params.hpp)
    GetParam = 0x05,      // u8 ParamId; answered by ParamValue
    SaveParams = 0x06,    // no payload; answered by ParamsSaved
    // firmware -> host
    Boot = 0x80,          // struct Boot
    Telemetry = 0x81,     // struct Telemetry
    ParamValue = 0x82,    // struct ParamValue
    ParamsSaved = 0x83,   // struct ParamsSaved
    FaultReport = 0x84,   // struct FaultReport, after Boot when the last reset was a crash
};

// Identify: open-loop excitation u(t) for system identification (Fig. 1), no feedback.
enum class Mode : uint8_t { MotorsOff = 0, PD = 1, CNF = 2, Identify = 3 };

// Fault flags carried in Boot and Telemetry (u16).
enum Fault : uint16_t {
    FaultGyroId = 1u << 0,       // L3GD20 identity/configuration check failed: never driven
    FaultAccelId = 1u << 1,      // LSM303DLHC identity/configuration check failed: never driven
    FaultI2C = 1u << 2,          // a sensor transfer failed or timed out (this period: motors safe)
    FaultOverrun = 1u << 3,      // a period was signalled before the previous one finished
    FaultLinkRx = 1u << 4,       // a frame was dropped or a command refused since the last frame
    FaultClock = 1u << 5,        // Boot: the 48 MHz PLL clock could not be set up (motors never driven)
    FaultCrashReset = 1u << 6,   // Boot: the previous reset came from the fault handler
    FaultSensorValue = 1u << 7,  // the gyro reading is stuck or beyond 95 % of full scale: motors safe
    FaultLinkSilent = 1u << 8,   // no valid frame for link_timeout_s: motors safe
    FaultParamsDefault = 1u << 9,  // the stored parameters were not usable: defaults in force
    FaultParamsSave = 1u << 10,    // the last SaveParams failed
    FaultHse = 1u << 11,           // the crystal did not start at boot: the PLL runs from HSI/2
    FaultImage = 1u << 12,         // the image does not match its trailer (CRC-32): never armed, never driven
    FaultSensorCheck = 1u << 13,   // a sensor's identity or configuration read back wrong in flight: motors safe
};

// Where the parameters in force at boot came from (Boot.param_source).
enum class ParamSource : uint8_t {
    Stored = 0,     // the flash page, CRC and layout checked
    Erased = 1,     // no page saved yet: defaults
    Corrupt = 2,    // bad magic or CRC: defaults
    OldLayout = 3,  // saved by another layout version: defaults
    Invalid = 4,    // CRC good but a value outside its range: defaults
};

enum class SaveResult : uint8_t { Saved = 0, RefusedArmed = 1, EraseFailed = 2, ProgramFailed = 3, VerifyFailed = 4 };

// Telemetry.status bits.
enum Status : uint8_t {
    StatusArmed = 1u << 0,       // Arm accepted and not withdrawn
    StatusObserver = 1u << 1,    // observer on
    StatusBiasDone = 1u << 2,    // gyro bias estimated
    StatusEscReady = 1u << 3,    // the ESCs have seen esc_min for esc_arming_s
    StatusDriven = 1u << 4,      // the motors were driven this period
};

#pragma pack(push, 1)
struct Boot {
    uint8_t protocol;          // kProtocolVersion
    uint8_t reset_flags;       // RCC_CSR[31:24] at boot: LPWR WWDG IWDG SFT POR PIN OBL (RM0091 6.4.10)
    uint16_t firmware_version;
    uint16_t faults;
    uint8_t param_source;      // ParamSource
    uint8_t reserved;
};
static_assert(sizeof(Boot) == 8, "boot layout is part of the protocol");

struct Telemetry {
    uint32_t loop_count;
    float reference_rad;
    float angle_rad;      // complementary-filter estimate y
    float rate_rad_s;     // gyro rate yd, bias removed
    float command;        // normalised differential command u
    float disturbance;    // observer estimate dhat (normalised command units; 0 when off)
    uint8_t mode;
    uint8_t status;       // Status bits
    uint16_t faults;
    uint16_t overruns;    // periods whose work did not finish in time
    uint16_t stack_free;  // [bytes] never-touched stack (painted watermark), lowest so far
    uint16_t work_us;     // [us] from the period's timer update to this frame being queued
};
static_assert(sizeof(Telemetry) == 34, "telemetry layout is part of the protocol");

struct ParamValue {
    uint8_t id;
    uint8_t known;  // 1: id exists, value valid; 0: unknown id
    float value;
};
static_assert(sizeof(ParamValue) == 6, "param value layout is part of the protocol");

struct ParamsSaved {
    uint8_t result;     // SaveResult
    uint32_t sequence;  // save counter stored in the page (0 if nothing was saved)
};
static_assert(sizeof(ParamsSaved) == 5, "params saved layout is part of the protocol");

struct FaultReport {
    uint32_t count;      // fault resets since the record was last invalid
    uint32_t exception;  // IPSR exception number (3 = HardFault)
    uint32_t pc;         // stacked PC
    uint32_t lr;         // stacked LR
    uint32_t xpsr;       // stacked xPSR
};
static_assert(sizeof(FaultReport) == 20, "fault report layout is part of the protocol");
#pragma pack(pop)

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
    // The line went quiet mid-frame (the sender reset, say): drop the partial frame so the
    // next start-of-frame is not swallowed as its payload. Receivers call this after an
    // inter-byte gap (LINK.md: 1 ms).
    void resync() {
        if (state_ != State::Sof) ++dropped_;
        state_ = State::Sof;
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
