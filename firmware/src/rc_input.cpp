// SPDX-License-Identifier: MIT
// SBUS receiver input: RM0091 §27.5 (USART functional description), §27.8 (registers).
#include "rc_input.hpp"

#include "board.hpp"
#include "cortex_m.hpp"
#include "regs/usart.hpp"

namespace rc_input {
namespace {

using usart::Cr1;
using usart::Cr2;
using usart::Icr;
using usart::Isr;

usart::Registers &rc_usart() { return usart::regs(board::kRcUsart); }

constexpr unsigned kBitsPerChannel = 11;
constexpr unsigned kFlagsByte = 23;
constexpr float kUsAtZero = 880.0f, kUsPerValue = 0.625f, kStickLow_us = 1000.0f, kStickSpan_us = 1000.0f;
constexpr uint16_t kCentreValue = 992;  // 1500 us

uint8_t g_frame[kFrameBytes];
unsigned g_index = 0;
bool g_frame_bad = false;
volatile uint16_t g_value = 0;  // the reference channel of the newest good frame
volatile bool g_new = false;
volatile uint32_t g_frames = 0, g_dropped = 0;

constexpr reg::Bits<Isr> kRxErrorFlags = Isr::PE | Isr::FE | Isr::NF | Isr::ORE;
constexpr reg::Bits<Icr> kRxErrorClears = Icr::PECF | Icr::FECF | Icr::NCF | Icr::ORECF;

void end_frame() {
    if (!g_frame_bad && g_frame[kFrameBytes - 1] == kFooter) {
        const bool failsafe = (g_frame[kFlagsByte] & kFlagFailsafe) != 0;
        g_value = failsafe ? kCentreValue : channel_value(g_frame + 1, board_config::kRcReferenceChannel);
        g_new = true;
        g_frames = g_frames + 1u;
    } else {
        g_dropped = g_dropped + 1u;
    }
    g_index = 0;
    g_frame_bad = false;
}

}  // namespace

uint16_t channel_value(const uint8_t *bytes, unsigned channel) {
    uint32_t v = 0;
    const unsigned first = (channel - 1u) * kBitsPerChannel;
    for (unsigned b = 0; b < kBitsPerChannel; ++b) {
        const unsigned bit = first + b;
        v |= ((bytes[bit / 8u] >> (bit % 8u)) & 1u) << b;
    }
    return static_cast<uint16_t>(v);
}

float angle_of(uint16_t value, float lo_rad, float hi_rad) {
    const float us = kUsAtZero + kUsPerValue * static_cast<float>(value);
    return lo_rad + (us - kStickLow_us) / kStickSpan_us * (hi_rad - lo_rad);
}

void init(uint32_t pclk_hz) {
    auto &u = rc_usart();
    // The format and BRR while UE = 0 (RM0091 §27.8.2, §27.8.4); oversampling 16: BRR = f / baud.
    u.cr1.write(reg::Bits<Cr1>());
    u.brr.write(usart::Brr::BRR::of((pclk_hz + kSbusBaud / 2u) / kSbusBaud));
    u.cr2.write(Cr2::STOP::of(Cr2::kStop2) | Cr2::RXINV);
    const reg::Bits<Cr1> format = Cr1::M0 | Cr1::PCE | Cr1::RE | Cr1::RXNEIE | Cr1::IDLEIE;  // 9-bit word: 8 data + even parity
    u.cr1.write(format);
    u.cr1.write(format | Cr1::UE);
}

bool take_reference(float &rad) {
    uint16_t value;
    {
        cortex::CriticalSection lock;
        if (!g_new) return false;
        g_new = false;
        value = g_value;
    }
    rad = angle_of(value, board_config::kRcRangeMinRad, board_config::kRcRangeMaxRad);
    return true;
}

uint32_t frames() { return g_frames; }
uint32_t dropped() { return g_dropped; }

}  // namespace rc_input

extern "C" void RcInput_IRQHandler() {
    using namespace rc_input;
    auto &u = rc_usart();
    const reg::Bits<Isr> isr = u.isr.read();
    // The idle line after a frame comes before any byte pending with it: a new frame starts.
    if (isr.any(Isr::IDLE)) {
        u.icr.write(Icr::IDLECF);
        if (g_index != 0) end_frame();  // a short frame: dropped
    }
    // RXNEIE also interrupts on ORE, which must be cleared (RM0091 §27.8.1); the frame with a
    // lost or damaged byte is dropped.
    const bool error = isr.any(kRxErrorFlags);
    if (error) u.icr.write(kRxErrorClears);
    if (error && g_index != 0) g_frame_bad = true;
    if (!isr.any(Isr::RXNE)) return;
    const uint8_t byte = static_cast<uint8_t>(usart::Rdr::DATA8::get(u.rdr.read()));  // bit 8 is the parity bit
    if (g_index == 0 && (byte != kHeader || error)) return;  // not a frame's start: wait for the next idle line
    g_frame[g_index++] = byte;
    if (g_index == kFrameBytes) end_frame();
}
