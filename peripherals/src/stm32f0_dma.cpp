// SPDX-License-Identifier: MIT
// STM32F0 DMA: per-channel CCR/CNDTR/CPAR/CMAR, peripheral and memory
// increments and sizes, circular mode, memory-to-memory, TC/HT/TE flags and
// interrupts. Requests are level signals polled from the peripherals. RM0091
// section 10.
#include "hil/stm32f0_dma.hpp"

#include <cstdio>

namespace hil {
using namespace dma;

namespace {
unsigned bytes_of(uint32_t size_code) { return size_code == 0 ? 1 : size_code == 1 ? 2 : 4; }
// RM0091 10.6.3: with EN = 1 only EN and the interrupt enables may change.
constexpr uint32_t kCcrLive = EN.mask() | TCIE.mask() | HTIE.mask() | TEIE.mask();
}  // namespace

Stm32f0Dma::Stm32f0Dma(EventSink &sink, DmaBus bus, std::function<void(unsigned, bool)> irq)
    : sink_(sink), bus_(std::move(bus)), irq_(std::move(irq)) {
    reset(0);
}

void Stm32f0Dma::reset(Time) {
    for (unsigned c = 0; c < kChannels; ++c) {
        ch_[c] = Channel{};
        if (level_[c]) irq_(c, false);
        level_[c] = false;
    }
    isr_ = kIsr.reset();
}

void Stm32f0Dma::update_irq(unsigned c) {
    const uint32_t flags = kIsrFields[c].get(isr_);
    const uint32_t ccr = ch_[c].ccr;
    const bool level = (TCIF.on(flags) && TCIE.on(ccr)) || (HTIF.on(flags) && HTIE.on(ccr)) ||
                       (TEIF.on(flags) && TEIE.on(ccr));
    if (level != level_[c]) {
        level_[c] = level;
        irq_(c, level);
    }
}

bool Stm32f0Dma::transfer(unsigned c, Time now) {
    Channel &k = ch_[c];
    const bool from_memory = DIR.on(k.ccr);  // DIR = 1: memory -> peripheral
    const unsigned psize = bytes_of(PSIZE.get(k.ccr)), msize = bytes_of(MSIZE.get(k.ccr));
    const uint32_t src = from_memory ? k.mcur : k.pcur, dst = from_memory ? k.pcur : k.mcur;
    const unsigned ssize = from_memory ? msize : psize, dsize = from_memory ? psize : msize;
    uint32_t value = 0;
    const bool ok_read = bus_.read(src, ssize, now, value);
    const uint32_t out = dsize >= ssize ? value : value & ((1u << (8 * dsize)) - 1u);  // RM0091 table 27
    const bool ok_write = ok_read && bus_.write(dst, dsize, out, now);
    if (!ok_read || !ok_write) {
        isr_ |= kIsrFields[c].put(0, TEIF.bit() | GIF.bit());  // RM0091 10.4.6: a bus error disables the channel
        k.ccr &= ~EN.bit();
        char b[96];
        std::snprintf(b, sizeof b, "DMA1 channel %u transfer error at 0x%08X -> 0x%08X", c + 1, src, dst);
        sink_.guest_error(now, CCR1 + kChannelStride * c, b);
        update_irq(c);
        return false;
    }
    if (PINC.on(k.ccr)) k.pcur += psize;
    if (MINC.on(k.ccr)) k.mcur += msize;
    --k.cndtr;
    if (k.cndtr == k.reload / 2) isr_ |= kIsrFields[c].put(0, HTIF.bit() | GIF.bit());
    if (k.cndtr == 0) {
        isr_ |= kIsrFields[c].put(0, TCIF.bit() | GIF.bit());
        if (on_end_of_transfer) on_end_of_transfer(c);
        if (CIRC.on(k.ccr)) {  // reload count and addresses
            k.cndtr = k.reload;
            k.pcur = k.cpar;
            k.mcur = k.cmar;
        }
    }
    update_irq(c);
    return true;
}

void Stm32f0Dma::service(Time now) {
    if (serving_) return;  // a transfer's own bus access re-enters through the chip
    serving_ = true;
    for (unsigned c = 0; c < kChannels; ++c) {
        Channel &k = ch_[c];
        // Bounded: at most the programmed count per call (circular channels wait for the next event).
        for (uint32_t n = 0; EN.on(k.ccr) && k.cndtr > 0 && n < 65536; ++n) {
            const bool mem2mem = MEM2MEM.on(k.ccr);
            if (!mem2mem && !(request[c] && request[c]())) break;
            if (!transfer(c, now)) break;
            if (CIRC.on(k.ccr) && k.cndtr == k.reload && !mem2mem) break;
        }
    }
    serving_ = false;
}

uint32_t Stm32f0Dma::read(uint32_t offset, unsigned, Time now) {
    if (offset == ISR) return kIsr.read(isr_);
    if (offset == IFCR) return kIfcr.read(0);  // write-only: reads its reset value
    if (offset >= CCR1 && offset < CCR1 + kChannelStride * kChannels) {
        const unsigned c = (offset - CCR1) / kChannelStride;
        switch ((offset - CCR1) % kChannelStride) {
        case CCR: return kCcr.read(ch_[c].ccr);
        case CNDTR: return kCndtr.read(ch_[c].cndtr);
        case CPAR: return kCpar.read(ch_[c].cpar);
        case CMAR: return kCmar.read(ch_[c].cmar);
        default: break;
        }
    }
    sink_.guest_error(now, offset, "DMA1 read of reserved offset");
    return 0;
}

void Stm32f0Dma::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    if (offset == ISR) { sink_.guest_error(now, offset, "DMA_ISR is read-only"); return; }
    if (offset == IFCR) {
        for (unsigned c = 0; c < kChannels; ++c) {
            uint32_t clear = kIfcrFields[c].get(v);
            if (GIF.on(clear)) clear = GIF.bit() | TCIF.bit() | HTIF.bit() | TEIF.bit();  // CGIF clears all four
            uint32_t flags = kIsrFields[c].get(isr_) & ~clear;
            // GIF stays while any other flag of the channel remains.
            flags = GIF.put(flags, TCIF.on(flags) || HTIF.on(flags) || TEIF.on(flags));
            isr_ = kIsrFields[c].put(isr_, flags);
            update_irq(c);
        }
        return;
    }
    if (offset >= CCR1 && offset < CCR1 + kChannelStride * kChannels) {
        const unsigned c = (offset - CCR1) / kChannelStride;
        Channel &k = ch_[c];
        const bool enabled = EN.on(k.ccr);
        switch ((offset - CCR1) % kChannelStride) {
        case CCR:
            if (!enabled && EN.on(v)) {  // enabling latches the programmed count and addresses
                k.reload = k.cndtr;
                k.pcur = k.cpar;
                k.mcur = k.cmar;
            }
            k.ccr = enabled ? ((k.ccr & ~kCcrLive) | (kCcr.write(k.ccr, v) & kCcrLive)) : kCcr.write(k.ccr, v);
            update_irq(c);
            service(now);
            return;
        case CNDTR: case CPAR: case CMAR:
            if (enabled) {  // RM0091 10.6.4-10.6.6: written only while the channel is disabled
                sink_.guest_error(now, offset, "DMA1 channel " + std::to_string(c + 1) + " configured while EN=1; ignored");
                return;
            }
            if ((offset - CCR1) % kChannelStride == CNDTR) k.cndtr = kCndtr.write(k.cndtr, v);
            else if ((offset - CCR1) % kChannelStride == CPAR) k.cpar = kCpar.write(k.cpar, v);
            else k.cmar = kCmar.write(k.cmar, v);
            return;
        default: break;
        }
    }
    sink_.guest_error(now, offset, "DMA1 write of reserved offset");
}

}  // namespace hil
