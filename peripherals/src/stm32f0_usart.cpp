// SPDX-License-Identifier: MIT
// STM32F0 USART, asynchronous mode: BRR-derived frame timing in virtual time,
// TDR/shift-register double buffering (TXE, TC), receive with RXNE/ORE/FE,
// and the interrupt line. RM0091 section 27.
#include "hil/stm32f0_usart.hpp"

#include <cmath>
#include <cstdio>

namespace hil {
using namespace usart;

namespace {
constexpr double kBaudTolerance = 0.03;  // beyond ~3% mismatch a 16x receiver mis-samples (RM0091 27.5.5)
constexpr uint32_t kIcrMask = 0x00121B5Fu;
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
    tc_ = true;  // RM0091 27.8.8: ISR resets to 0x0000 00C0 (TXE, TC)
    tdr_ = shift_ = rdr_ = 0;
    shift_end_ = kNever;
    sched_.cancel(event_);
    drive_irq(false);
}

double Stm32f0Usart::baud() const {
    const double f = static_cast<double>(kernel_hz_());
    if (OVER8.on(cr1_)) {
        const uint32_t div = (brr_ & 0xFFF0u) | ((brr_ & 0x7u) << 1);
        return div ? 2.0 * f / div : 0.0;
    }
    return brr_ >= 16 ? f / brr_ : 0.0;  // BRR < 16 is invalid with 16x oversampling
}

Time Stm32f0Usart::frame_time() const {
    const double b = baud();
    if (b <= 0) return kNever;
    const unsigned data_bits = M1.on(cr1_) ? 7 : (M0.on(cr1_) ? 9 : 8);  // parity is inside the word
    static const double stop_bits[4] = {1.0, 0.5, 2.0, 1.5};
    const double bits = 1.0 + data_bits + stop_bits[STOPBITS.get(cr2_)];
    return static_cast<Time>(std::llround(bits * 1e9 / b));
}

void Stm32f0Usart::advance(Time now) {
    while (shifting_ && shift_end_ <= now) {
        const Time t = shift_end_;
        if (on_transmit) on_transmit(t, shift_);
        if (tdr_full_) {
            shift_ = tdr_;
            tdr_full_ = false;
            shift_end_ = t + frame_time();
        } else {
            shifting_ = false;
            tc_ = true;
            shift_end_ = kNever;
        }
    }
}

void Stm32f0Usart::receive(Time t, uint8_t byte, double sender_baud) {
    advance(t);
    if (!UE.on(cr1_) || !RE.on(cr1_)) {
        sink_.event(t, "uart_rx_lost", std::string(name_) + ": receiver disabled");
        return;
    }
    const double b = baud();
    if (b <= 0 || std::fabs(b - sender_baud) / sender_baud > kBaudTolerance) {
        flags_ |= FE.bit();  // stop bit sampled low: framing error, data garbled
        byte = static_cast<uint8_t>(byte ^ 0x5A);
    }
    if (rxne_) {
        if (!OVRDIS.on(cr3_)) flags_ |= ORE.bit();  // RM0091 27.5.5: the new byte is lost
    } else {
        rdr_ = byte;
        rxne_ = true;
    }
    update_irq();
    schedule();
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
                       (PE.on(flags_) && PEIE.on(cr1_)) ||
                       ((flags_ & (FE.mask() | NF.mask() | ORE.mask())) && EIE.on(cr3_));
    drive_irq(level);
}

void Stm32f0Usart::schedule() {
    if (shifting_) sched_.at(event_, shift_end_);
    else sched_.cancel(event_);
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

void Stm32f0Usart::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    advance(now);
    switch (offset) {
    case CR1:
        cr1_ = v & 0x1FFFFFFFu;
        if (!UE.on(cr1_)) {  // RM0091 27.8.1: UE=0 stops the transmitter and resets the flags
            shifting_ = tdr_full_ = false;
            tc_ = true;
            shift_end_ = kNever;
        }
        if (PCE.on(cr1_) || MME.on(cr1_) || UESM.on(cr1_))
            sink_.unmodelled(now, offset, std::string(name_) + "_CR1: parity/mute/wake-up not modelled");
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
        break;
    case ICR:
        flags_ &= ~(v & kIcrMask & (PE.mask() | FE.mask() | NF.mask() | ORE.mask() | IDLE.mask()));
        if (TC.on(v)) tc_ = false;
        break;
    case TDR: {
        if (!UE.on(cr1_) || !TE.on(cr1_)) {  // RM0091 27.5.2: UE and TE are set before TDR is written
            sink_.guest_error(now, offset, std::string(name_) + "_TDR written with UE or TE clear; byte not sent");
            break;
        }
        const uint8_t byte = static_cast<uint8_t>(v);
        if (!shifting_) {
            shift_ = byte;
            shifting_ = true;
            tc_ = false;
            shift_end_ = now + frame_time();
        } else if (!tdr_full_) {
            tdr_ = byte;
            tdr_full_ = true;
        } else {  // RM0091 27.8.11: TDR is written only when TXE=1
            sink_.guest_error(now, offset, std::string(name_) + "_TDR written while TXE=0; previous byte overwritten");
            tdr_ = byte;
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
