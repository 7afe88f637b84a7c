// SPDX-License-Identifier: MIT
// STM32F0 USART, asynchronous mode: BRR-derived frame timing in virtual time,
// TDR/shift-register double buffering (TXE, TC), word length, parity, bit order and
// inversions, a receiver that samples the sender's wire (RXNE/ORE/FE/PE/NF), idle line,
// receiver timeout, character match, auto-baud, LIN break, half-duplex and the interrupt
// line. RM0091 section 27.
#include "hil/stm32f0_usart.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hil {
using namespace usart;

namespace {
constexpr uint32_t kIcrMask = 0x00121B5Fu;
// The latched flags this model sets, which ICR clears (27.8.9).
constexpr uint32_t kClearableFlags =
    PE.mask() | FE.mask() | NF.mask() | ORE.mask() | IDLE.mask() | LBDF.mask() | RTOF.mask() | CMF.mask();
// 27.5.10: in LIN mode SBKRQ sends 13 low bits; every break is followed by two high bits.
constexpr unsigned kLinBreakBits = 13;
constexpr double kBreakStopBits = 2.0;
// 27.5.3 (figures "Data sampling when oversampling by 16/8"): a bit is sampled at its
// 8th, 9th and 10th sixteenth (4th..6th eighth with OVER8), taken here as the centre of
// those sample clocks; ONEBIT keeps the middle one.
constexpr double kSamples16[3] = {7.5 / 16, 8.5 / 16, 9.5 / 16};
constexpr double kSamples8[3] = {3.5 / 8, 4.5 / 8, 5.5 / 8};
// USART_BRR must be at least 16 (27.5.4); an auto-baud measurement below is an error (27.5.6).
constexpr uint32_t kMinUsartDiv = 16;

double stop_bits_of(uint32_t cr2) {
    static const double stop_bits[4] = {1.0, 0.5, 2.0, 1.5};  // STOP[1:0] (27.8.2)
    return stop_bits[STOPBITS.get(cr2)];
}
}  // namespace

bool parity_bit(uint32_t v, unsigned bits, UartFrame::Parity p) {
    unsigned ones = 0;
    for (unsigned i = 0; i < bits; ++i) ones += (v >> i) & 1u;
    const bool odd_count = ones & 1u;
    return p == UartFrame::Parity::even ? odd_count : (p == UartFrame::Parity::odd ? !odd_count : false);
}

std::vector<uint8_t> UartFrame::wire_bits() const {
    std::vector<uint8_t> bits;
    const unsigned stop = static_cast<unsigned>(std::ceil(stop_bits));
    if (break_bits) {
        bits.assign(break_bits, 0);
        bits.insert(bits.end(), stop, 1);
        return bits;
    }
    bits.push_back(0);  // start bit
    for (unsigned j = 0; j < data_bits; ++j) {
        const unsigned i = msb_first ? data_bits - 1 - j : j;
        bits.push_back(static_cast<uint8_t>(((data >> i) & 1u) ^ (data_inverted ? 1u : 0u)));
    }
    if (parity != Parity::none)
        bits.push_back(static_cast<uint8_t>(parity_bit(data, data_bits, parity) ^ data_inverted));
    bits.insert(bits.end(), stop, 1);
    return bits;
}

double UartFrame::bit_times() const {
    if (break_bits) return break_bits + stop_bits;
    return 1.0 + data_bits + (parity != Parity::none ? 1.0 : 0.0) + stop_bits;
}

Stm32f0Usart::Stm32f0Usart(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq,
                           std::function<uint64_t()> kernel_hz)
    : TimedBlock(name, sink, sched, std::move(irq), std::move(kernel_hz)) {
    reset(0);
}

void Stm32f0Usart::reset(Time) {
    cr1_ = cr2_ = cr3_ = brr_ = gtpr_ = rtor_ = 0;
    flags_ = 0;
    tdr_full_ = shifting_ = rxne_ = false;
    break_pending_ = shifting_break_ = false;
    tc_ = true;  // RM0091 27.8.8: ISR resets to 0x0000 00C0 (TXE, TC)
    tdr_ = shift_ = rdr_ = 0;
    shift_end_ = idle_at_ = rto_at_ = kNever;
    sched_.cancel(event_);
    drive_irq(false);
}

double Stm32f0Usart::baud() const {
    const double f = static_cast<double>(kernel_hz_());
    if (OVER8.on(cr1_)) {
        const uint32_t div = (brr_ & 0xFFF0u) | ((brr_ & 0x7u) << 1);
        return div ? 2.0 * f / div : 0.0;
    }
    return brr_ >= kMinUsartDiv ? f / brr_ : 0.0;  // BRR < 16 is invalid with 16x oversampling
}

double Stm32f0Usart::bit_time_s() const {
    const double b = baud();
    return b > 0 ? 1.0 / b : 0.0;
}

// M[1:0] (27.8.1): 00 8 bits, 01 9 bits, 10 7 bits; with PCE the parity bit is the MSB.
unsigned Stm32f0Usart::word_bits() const { return M1.on(cr1_) ? 7 : (M0.on(cr1_) ? 9 : 8); }

Time Stm32f0Usart::frame_time() const {
    const double b = baud();
    if (b <= 0) return kNever;
    const double bits = 1.0 + word_bits() + stop_bits_of(cr2_);
    return static_cast<Time>(std::llround(bits * 1e9 / b));
}

UartFrame Stm32f0Usart::tx_format(uint16_t word) const {
    UartFrame f;
    const bool parity = PCE.on(cr1_);
    f.data_bits = word_bits() - (parity ? 1 : 0);
    f.data = static_cast<uint16_t>(word & low_mask(f.data_bits));
    f.parity = !parity ? UartFrame::Parity::none : (PS.on(cr1_) ? UartFrame::Parity::odd : UartFrame::Parity::even);
    f.stop_bits = stop_bits_of(cr2_);
    f.inverted = TXINV.on(cr2_);
    f.data_inverted = DATAINV.on(cr2_);
    f.msb_first = MSBFIRST.on(cr2_);
    return f;
}

void Stm32f0Usart::start_shift(Time t) {
    shifting_ = true;
    tc_ = false;
    if (break_pending_) {
        break_pending_ = false;
        shifting_break_ = true;
        const double low = LINEN.on(cr2_) ? kLinBreakBits : 1.0 + word_bits() + 1.0;  // 27.5.2 "Break characters"
        shift_end_ = t + static_cast<Time>(std::llround((low + kBreakStopBits) * bit_time_s() * 1e9));
    } else {
        shift_end_ = t + frame_time();
    }
}

void Stm32f0Usart::finish_frame(Time t) {
    UartFrame f;
    if (shifting_break_) {
        shifting_break_ = false;
        f.break_bits = LINEN.on(cr2_) ? kLinBreakBits : word_bits() + 2;
        f.stop_bits = kBreakStopBits;
        f.inverted = TXINV.on(cr2_);
    } else {
        f = tx_format(shift_);
        if (on_transmit) on_transmit(t, static_cast<uint8_t>(f.data));
    }
    if (on_transmit_frame) on_transmit_frame(t, f);
    // 27.5.13: in half-duplex the receiver listens on the line the transmitter drives.
    if (HDSEL.on(cr3_) && UE.on(cr1_) && RE.on(cr1_)) receive_on_line(t, f, baud());
    if (break_pending_) {
        start_shift(t);
    } else if (tdr_full_) {
        shift_ = tdr_;
        tdr_full_ = false;
        start_shift(t);
    } else {
        shifting_ = false;
        tc_ = true;
        shift_end_ = kNever;
    }
}

void Stm32f0Usart::advance(Time now) {
    for (;;) {
        const Time tx = shifting_ ? shift_end_ : kNever;
        const Time next = std::min({tx, idle_at_, rto_at_});
        if (next > now || next == kNever) break;
        if (next == tx) {
            finish_frame(next);
        } else if (next == idle_at_) {
            flags_ |= IDLE.bit();  // 27.8.8: the line idle for one frame after a reception
            idle_at_ = kNever;
        } else {
            flags_ |= RTOF.bit();  // 27.8.6, 27.8.8: RTO bit times since the last stop bit, no new start bit
            rto_at_ = kNever;
        }
    }
}

// The receiver of 27.5.3 on the sender's wire: the start bit is the first falling edge,
// each bit is sampled at its centre sample clocks from there, at the receiver's own rate.
Stm32f0Usart::Decoded Stm32f0Usart::decode(const UartFrame &f, double sender_baud, double receiver_baud,
                                           double *abr_bit_s) const {
    Decoded d;
    const std::vector<uint8_t> bits = f.wire_bits();
    const unsigned rx_inv = RXINV.on(cr2_) ? 1u : 0u;
    const unsigned line_inv = f.inverted ? 1u : 0u;
    const auto seen = [&](long i) -> unsigned {  // the level the receiver sees in sender bit i
        const unsigned level = (i < 0 || i >= static_cast<long>(bits.size())) ? 1u : bits[static_cast<size_t>(i)];
        return level ^ line_inv ^ rx_inv;
    };
    const long n = static_cast<long>(bits.size());
    const auto next_edge = [&](long from, unsigned to_level) -> long {  // first bit >= from at to_level after the other
        if (from < 0) return -1L;
        for (long i = from; i <= n; ++i)
            if (seen(i) == to_level && seen(i - 1) != to_level) return i;
        return -1;
    };
    const long start = next_edge(0, 0);
    if (start < 0) return d;
    const double sender_bit = 1.0 / sender_baud;
    double rx_bit = receiver_baud > 0 ? 1.0 / receiver_baud : 0.0;
    if (abr_bit_s) {
        // 27.5.6: mode 0 times the start bit, mode 1 start bit + bit 0 (falling to falling
        // edge), modes 2 (0x7F) and 3 (0x55) the eight bits from the start bit's falling
        // edge to the falling edge of bit 7.
        long end = -1;
        double bits_measured = 1;
        switch (ABRMOD.get(cr2_)) {
        case 0: end = next_edge(start + 1, 1); break;
        case 1: end = next_edge(next_edge(start + 1, 1), 0); bits_measured = 2; break;
        case 2: end = next_edge(next_edge(start + 1, 1), 0); bits_measured = 8; break;
        default: {
            long e = start;
            for (int k = 0; k < 4 && e >= 0; ++k) e = next_edge(next_edge(e + 1, 1), 0);
            end = e;
            bits_measured = 8;
            break;
        }
        }
        *abr_bit_s = end > start ? (end - start) * sender_bit / bits_measured : 0.0;
        rx_bit = *abr_bit_s;
    }
    if (rx_bit <= 0) return d;
    const bool over8 = OVER8.on(cr1_);
    const double *frac = over8 ? kSamples8 : kSamples16;
    const bool one_bit = ONEBIT.on(cr3_);
    const double t_start = start * sender_bit;
    const auto sample = [&](unsigned k) -> unsigned {  // majority of the bit's samples; NF on disagreement
        unsigned ones = 0, count = 0;
        for (unsigned s = one_bit ? 1 : 0; s < (one_bit ? 2u : 3u); ++s) {
            const double tau = t_start + (k + frac[s]) * rx_bit;
            ones += seen(static_cast<long>(std::floor(tau / sender_bit)));
            ++count;
        }
        if (ones != 0 && ones != count) d.nf = true;
        return 2 * ones > count ? 1u : 0u;
    };
    if (sample(0) != 0) {  // 27.5.3: a start bit sampled high is not validated
        d.nf = false;
        return d;
    }
    d.started = true;
    const unsigned m = word_bits();
    const bool pce = PCE.on(cr1_);
    const unsigned data_bits = m - (pce ? 1 : 0);
    uint32_t wire = 0;
    for (unsigned j = 0; j < m; ++j) wire |= sample(1 + j) << j;
    if (DATAINV.on(cr2_)) wire ^= low_mask(m);
    uint32_t data = 0;
    for (unsigned j = 0; j < data_bits; ++j) {
        const unsigned i = MSBFIRST.on(cr2_) ? data_bits - 1 - j : j;
        data |= ((wire >> j) & 1u) << i;
    }
    d.word = static_cast<uint16_t>(data);
    if (pce) {
        const uint32_t p = (wire >> data_bits) & 1u;
        d.word = static_cast<uint16_t>(d.word | (p << data_bits));  // 27.8.10: RDR's MSB is the parity bit
        d.pe = parity_bit(data, data_bits, PS.on(cr1_) ? UartFrame::Parity::odd : UartFrame::Parity::even) != (p != 0);
    }
    d.wire = static_cast<uint16_t>(wire);
    // 27.5.3: the first stop bit is sampled (not a half one); sampled low it is a framing error.
    if (stop_bits_of(cr2_) != 0.5 && sample(1 + m) == 0) d.fe = true;
    if (LINEN.on(cr2_)) {  // 27.5.10: LBDL 0 detects 10 low bits, 1 detects 11
        const unsigned need = LBDL.on(cr2_) ? 11 : 10;
        unsigned low = 0;
        while (low < need && sample(low) == 0) ++low;
        d.lbd = low >= need;
    }
    return d;
}

void Stm32f0Usart::receive(Time t, uint8_t byte, double sender_baud) {
    UartFrame f;
    f.data = byte;
    receive_frame(t, f, sender_baud);
}

void Stm32f0Usart::receive_frame(Time t, const UartFrame &frame, double sender_baud) {
    if (!(sender_baud > 0)) {
        sink_.event(t, "uart_rx_lost", std::string(name_) + ": sender baud not positive");
        return;
    }
    // A new start bit ends the idle line: IDLE and RTOF only if they fell due before it.
    const Time start = t - static_cast<Time>(std::llround(frame.bit_times() * 1e9 / sender_baud));
    advance(std::min(start, t));
    idle_at_ = rto_at_ = kNever;
    advance(t);
    if (!UE.on(cr1_) || !RE.on(cr1_)) {
        sink_.event(t, "uart_rx_lost", std::string(name_) + ": receiver disabled");
        return;
    }
    receive_on_line(t, frame, sender_baud);
    update_irq();
    schedule();
}

void Stm32f0Usart::receive_on_line(Time t, const UartFrame &frame, double sender_baud) {
    const bool abr = ABREN.on(cr2_) && !ABRF.on(flags_);
    double abr_bit_s = 0;
    const Decoded d = decode(frame, sender_baud, baud(), abr ? &abr_bit_s : nullptr);
    if (abr) {
        // 27.5.6: BRR takes the measured bit time in kernel clocks (USARTDIV; with OVER8
        // BRR[2:0] is USARTDIV[3:0] >> 1). ABRE when out of range or the pattern is wrong.
        const double f = static_cast<double>(kernel_hz_());
        const uint32_t div = static_cast<uint32_t>(std::llround(abr_bit_s * f * (OVER8.on(cr1_) ? 2.0 : 1.0)));
        const uint32_t pattern = d.wire & 0xFFu;
        bool ok = d.started && div >= kMinUsartDiv && div <= 0xFFFFu;
        switch (ABRMOD.get(cr2_)) {
        case 0: ok = ok && (pattern & 1u); break;
        case 1: ok = ok && (pattern & 3u) == 1u; break;
        case 2: ok = ok && pattern == 0x7Fu; break;
        default: ok = ok && pattern == 0x55u; break;
        }
        flags_ |= ABRF.bit();
        if (!ok) {
            flags_ |= ABRE.bit();
            return;
        }
        brr_ = OVER8.on(cr1_) ? ((div & 0xFFF0u) | ((div & 0xFu) >> 1)) : div;
    }
    if (!d.started) return;
    if (d.pe) flags_ |= PE.bit();
    if (d.fe) flags_ |= FE.bit();
    if (d.nf) flags_ |= NF.bit();
    if (d.lbd) flags_ |= LBDF.bit();
    if (rxne_) {
        if (!OVRDIS.on(cr3_)) flags_ |= ORE.bit();  // RM0091 27.5.5: the new byte is lost
    } else {
        rdr_ = d.word;
        rxne_ = true;
    }
    // 27.8.2 ADD: with the mute mode off, the whole 8-bit character is compared.
    if ((d.word & 0xFFu) == ADD.get(cr2_)) flags_ |= CMF.bit();
    // 27.8.8 IDLE: a whole frame of idle line after this stop bit. A frame sent back to back
    // starts right at this stop bit's end and is delivered when it ends, one frame time from
    // now, the instant the idle line would be due: 1 ns past it, that frame cancels it first
    // (else IDLE rose between the bytes of an SBUS frame, whatever the order of the two events).
    idle_at_ = frame_time() == kNever ? kNever : t + frame_time() + 1;
    rto_at_ = RTOEN.on(cr2_) ? t + static_cast<Time>(std::llround(RTO.get(rtor_) * bit_time_s() * 1e9)) : kNever;
}

void Stm32f0Usart::on_event(Time t) {
    advance(t);
    update_irq();
    schedule();
}

void Stm32f0Usart::update_irq() {
    const bool txe = !tdr_full_;
    const bool level = (txe && TXEIE.on(cr1_)) || (tc_ && TCIE.on(cr1_)) ||
                       ((rxne_ || ORE.on(flags_)) && RXNEIE.on(cr1_)) || (IDLE.on(flags_) && IDLEIE.on(cr1_)) ||
                       (PE.on(flags_) && PEIE.on(cr1_)) || (CMF.on(flags_) && CMIE.on(cr1_)) ||
                       (RTOF.on(flags_) && RTOIE.on(cr1_)) || (LBDF.on(flags_) && LBDIE.on(cr2_)) ||
                       ((flags_ & (FE.mask() | NF.mask() | ORE.mask())) && EIE.on(cr3_));
    drive_irq(level);
}

void Stm32f0Usart::schedule() {
    // IDLE and RTOF are settled at every access; they need a call of their own only for
    // the interrupt line, so a firmware without IDLEIE/RTOIE sees no extra events.
    Time next = shifting_ ? shift_end_ : kNever;
    if (IDLEIE.on(cr1_)) next = std::min(next, idle_at_);
    if (RTOIE.on(cr1_)) next = std::min(next, rto_at_);
    if (next != kNever) sched_.at(event_, next);
    else sched_.cancel(event_);
}

// A frame's end is a scheduled event; IDLE and RTOF, without their interrupts, are settled at
// each access (schedule()), so they bound how long ISR holds. Reading RDR takes the byte.
bool Stm32f0Usart::read_is_stable(uint32_t offset, Time now, Time &until) {
    switch (offset) {
    case CR1: case CR2: case CR3: case BRR: case GTPR: case RTOR: case RQR: case ICR: case TDR: return true;
    case ISR:
        advance(now);
        if (idle_at_ != kNever) until = std::min(until, idle_at_);
        if (rto_at_ != kNever) until = std::min(until, rto_at_);
        return true;
    default: return false;
    }
}

uint32_t Stm32f0Usart::peek(uint32_t offset, Time now) { return offset == RDR ? rdr_ : read(offset, 4, now); }

uint32_t Stm32f0Usart::read(uint32_t offset, unsigned, Time now) {
    advance(now);
    uint32_t v = 0;
    switch (offset) {
    case CR1: v = cr1_; break;
    case CR2: v = cr2_; break;
    case CR3: v = cr3_; break;
    case BRR: v = brr_; break;
    case GTPR: v = gtpr_; break;
    case RTOR: v = rtor_; break;
    case RQR: v = 0; break;
    case ISR:
        v = flags_ | (rxne_ ? RXNE.bit() : 0) | (tc_ ? TC.bit() : 0) | (tdr_full_ ? 0 : TXE.bit()) |
            (break_pending_ || shifting_break_ ? SBKF.bit() : 0) |
            (TE.on(cr1_) && UE.on(cr1_) ? TEACK.bit() : 0) | (RE.on(cr1_) && UE.on(cr1_) ? REACK.bit() : 0);
        break;
    case ICR: v = 0; break;
    case RDR:
        v = rdr_;
        rxne_ = false;
        break;
    case TDR: v = tdr_; break;
    default: sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset"); break;
    }
    update_irq();
    schedule();
    return v;
}

// Features the model lacks, reported on every write that turns them on (QEMU's LOG_UNIMP).
void Stm32f0Usart::report_unmodelled(Time now, uint32_t offset, uint32_t v) {
    std::string what;
    const auto gap = [&](bool on, const char *feature) {
        if (!on) return;
        what += what.empty() ? "" : ", ";
        what += feature;
    };
    switch (offset) {
    case CR1:
        gap(UESM.on(v), "wakeup from Stop (UESM)");
        gap(MME.on(v) || WAKE.on(v), "mute mode (MME/WAKE)");
        gap(EOBIE.on(v), "smartcard end of block (EOBIE)");
        gap(DEDT.on(v) || DEAT.on(v), "driver enable timing (DEDT/DEAT)");
        break;
    case CR2: gap(CLKEN.on(v), "synchronous mode (CLKEN)"); break;
    case CR3:
        gap(IREN.on(v) || IRLP.on(v), "IrDA (IREN/IRLP)");
        gap(SCEN.on(v) || NACK.on(v) || SCARCNT.on(v), "smartcard (SCEN/NACK/SCARCNT)");
        gap(RTSE.on(v) || CTSE.on(v) || CTSIE.on(v), "modem flow control (RTSE/CTSE/CTSIE)");
        gap(DEM.on(v) || DEP.on(v), "driver enable (DEM/DEP)");
        gap(WUFIE.on(v) || WUS.on(v), "wakeup from Stop (WUS/WUFIE)");
        gap(DDRE.on(v), "DMA disable on reception error (DDRE)");
        break;
    case RTOR: gap(BLEN.on(v), "smartcard block length (BLEN)"); break;
    case RQR: gap(MMRQ.on(v), "mute mode request (MMRQ)"); break;
    default: break;
    }
    if (what.empty()) return;
    static const char *const kRegName[] = {"CR1", "CR2", "CR3", "BRR", "GTPR", "RTOR", "RQR"};
    sink_.unmodelled(now, offset, std::string(name_) + "_" + kRegName[offset / 4] + ": " + what + " not modelled");
}

void Stm32f0Usart::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    advance(now);
    report_unmodelled(now, offset, v);
    switch (offset) {
    case CR1:
        cr1_ = v & 0x1FFFFFFFu;
        if (!UE.on(cr1_)) {  // RM0091 27.8.1: UE=0 discards the current operations and resets ISR's flags
            flags_ = 0;
            shifting_ = tdr_full_ = rxne_ = false;
            break_pending_ = shifting_break_ = false;
            tc_ = true;
            shift_end_ = idle_at_ = rto_at_ = kNever;
        }
        break;
    case CR2:
        // RM0091 27.8.2: CR2's fields are written only while UE=0.
        if (UE.on(cr1_)) sink_.guest_error(now, offset, std::string(name_) + "_CR2 written while UE=1");
        cr2_ = v;
        break;
    case CR3:
        cr3_ = v;
        break;
    case BRR:
        if (UE.on(cr1_)) {  // RM0091 27.8.4: BRR can be written only while UE=0
            sink_.guest_error(now, offset, std::string(name_) + "_BRR written while UE=1; ignored");
            break;
        }
        brr_ = v & 0xFFFFu;
        break;
    case GTPR: gtpr_ = v & 0xFFFFu; break;
    case RTOR: rtor_ = v; break;
    case RQR:
        if (RXFRQ.on(v)) rxne_ = false;
        if (ABRRQ.on(v)) flags_ &= ~(ABRF.mask() | ABRE.mask());  // 27.8.7: a new auto-baud on the next character
        if (SBKRQ.on(v)) {
            if (!UE.on(cr1_) || !TE.on(cr1_)) {
                sink_.guest_error(now, offset, std::string(name_) + "_RQR SBKRQ with UE or TE clear; no break sent");
            } else {
                break_pending_ = true;  // 27.5.2: after the character being sent
                if (!shifting_) start_shift(now);
            }
        }
        break;
    case ICR:
        flags_ &= ~(v & kIcrMask & kClearableFlags);
        if (TC.on(v)) tc_ = false;
        break;
    case TDR: {
        if (!UE.on(cr1_) || !TE.on(cr1_)) {  // RM0091 27.5.2: UE and TE are set before TDR is written
            sink_.guest_error(now, offset, std::string(name_) + "_TDR written with UE or TE clear; byte not sent");
            break;
        }
        const uint16_t word = static_cast<uint16_t>(DATA9.get(v));
        if (!shifting_) {
            shift_ = word;
            start_shift(now);
        } else if (!tdr_full_) {
            tdr_ = word;
            tdr_full_ = true;
        } else {  // RM0091 27.8.11: TDR is written only when TXE=1
            sink_.guest_error(now, offset, std::string(name_) + "_TDR written while TXE=0; previous byte overwritten");
            tdr_ = word;
        }
        break;
    }
    case ISR: case RDR: sink_.guest_error(now, offset, std::string(name_) + " write of read-only register"); break;
    default: sink_.guest_error(now, offset, std::string(name_) + " write of reserved offset"); break;
    }
    update_irq();
    schedule();
}

}  // namespace hil
