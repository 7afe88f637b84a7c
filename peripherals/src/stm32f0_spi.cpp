// SPDX-License-Identifier: MIT
// STM32F0 SPI in master mode: SCK from PCLK / 2^(BR+1) in virtual time, CPOL/CPHA
// and bit order handed to the device on the wire, data size 4-16 bits, the 32-bit
// TXFIFO and RXFIFO with FTLVL/FRLVL, FRXTH and data packing on 16-bit access,
// NSS in hardware and software (SSM/SSI, SSOE) with the mode fault, TXE/RXNE/BSY/
// OVR/MODF/CRCERR with their clearing sequences, the interrupt line, DMA requests,
// receive-only clocking, and the hardware CRC (CRCEN, CRCL, CRCNEXT, CRCPR,
// RXCRCR/TXCRCR). Slave mode, the TI frame format and I2S are reported as not
// modelled. RM0091 section 28 (28.5 SPI functional description, 28.9 registers).
#include "hil/stm32f0_spi.hpp"

#include <cstdio>

namespace hil {
using namespace spi;

namespace {
// FTLVL/FRLVL (28.9.3): 00 empty, 01 a quarter, 10 a half, 11 more than a half (full).
uint32_t fifo_level(size_t bytes) { return bytes >= 3 ? 3u : static_cast<uint32_t>(bytes); }
// The SPI CRC (28.5.12): a serial CRC of `width` bits over the frame's bits in wire order.
uint32_t crc_step(uint32_t crc, uint32_t wire, unsigned bits, uint32_t poly, unsigned width) {
    const uint32_t mask = low_mask(width), top = 1u << (width - 1);
    for (unsigned i = bits; i-- > 0;) {
        const bool feedback = ((crc & top) != 0) != (((wire >> i) & 1u) != 0);
        crc = (crc << 1) & mask;
        if (feedback) crc ^= poly & mask;
    }
    return crc;
}
constexpr uint32_t kDsMin = 3;  // DS 0000-0010 are not allowed and are forced to 0111 (28.9.2)
}  // namespace

Stm32f0Spi::Stm32f0Spi(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq,
                       std::function<uint64_t()> pclk_hz)
    : TimedBlock(name, sink, sched, std::move(irq), std::move(pclk_hz)) {
    reset(0);
}

void Stm32f0Spi::reset(Time) {
    cr1_ = kCr1.reset();
    cr2_ = kCr2.reset();
    crcpr_ = kCrcpr.reset();
    rxcrc_ = kRxcrcr.reset();
    txcrc_ = kTxcrcr.reset();
    i2scfgr_ = kI2scfgr.reset();
    i2spr_ = kI2spr.reset();
    ovr_ = modf_ = crcerr_ = ovr_dr_read_ = modf_sr_seen_ = false;
    txf_.clear();
    rxf_.clear();
    shifting_ = shifting_crc_ = crc_sent_ = false;
    shift_ = 0;
    shift_bits_ = 0;
    shift_end_ = kNever;
    sched_.cancel(event_);
    drive_irq(false);
}

unsigned Stm32f0Spi::data_bits() const { return DS.get(cr2_) + 1; }

double Stm32f0Spi::sck_hz() const {
    return static_cast<double>(kernel_hz_()) / static_cast<double>(2u << BR.get(cr1_));
}

Time Stm32f0Spi::frame_time() const { return cycles_to_ns(uint64_t{data_bits()} << (BR.get(cr1_) + 1), kernel_hz_()); }

// 28.5.9: RXNE at a quarter of the RXFIFO (one byte) with FRXTH, else at a half (two bytes).
bool Stm32f0Spi::rxne() const { return rxf_.size() >= (FRXTH.on(cr2_) ? 1u : 2u); }

bool Stm32f0Spi::master_running() const { return SPE.on(cr1_) && MSTR.on(cr1_) && !modf_; }

bool Stm32f0Spi::dma_tx_request() const { return TXDMAEN.on(cr2_) && txe(); }
bool Stm32f0Spi::dma_rx_request() const { return RXDMAEN.on(cr2_) && rxne(); }

uint32_t Stm32f0Spi::status() const {
    const bool busy = shifting_ || (master_running() && !txf_.empty());
    return (rxne() ? RXNE.bit() : 0) | (txe() ? TXE.bit() : 0) | (crcerr_ ? CRCERR.bit() : 0) |
           (modf_ ? MODF.bit() : 0) | (ovr_ ? OVR.bit() : 0) | (busy ? BSY.bit() : 0) |
           FRLVL.put(0, fifo_level(rxf_.size())) | FTLVL.put(0, fifo_level(txf_.size()));
}

void Stm32f0Spi::report_once(bool &done, Time now, uint32_t offset, const char *what) {
    if (done) return;
    done = true;
    sink_.unmodelled(now, offset, std::string(name_) + ": " + what);
}

void Stm32f0Spi::advance(Time now) {
    while (shifting_ && shift_end_ <= now) finish_frame(shift_end_);
}

// The next frame leaves at t: data from the TXFIFO, else the CRC after CRCNEXT, else in a
// receive-only mode a frame clocked for reception alone (28.5.8: the master clocks on while SPE=1).
void Stm32f0Spi::start_next(Time t) {
    shifting_ = shifting_crc_ = false;
    shift_end_ = kNever;
    if (!master_running()) return;
    const bool receive_only = RXONLY.on(cr1_) || (BIDIMODE.on(cr1_) && !BIDIOE.on(cr1_));
    const unsigned bits = data_bits();
    if (!receive_only && !txf_.empty()) {
        uint32_t frame = txf_.front();
        txf_.pop_front();
        if (frame_bytes() == 2 && !txf_.empty()) {
            frame |= uint32_t{txf_.front()} << 8;
            txf_.pop_front();
        }
        shift_ = frame & low_mask(bits);
        shift_bits_ = bits;
    } else if (!receive_only && CRCEN.on(cr1_) && CRCNEXT.on(cr1_) && !crc_sent_) {
        shift_bits_ = CRCL.on(cr1_) ? 16 : 8;
        shift_ = txcrc_ & low_mask(shift_bits_);
        shifting_crc_ = true;
    } else if (receive_only) {
        shift_ = 0;  // MOSI is not driven
        shift_bits_ = bits;
    } else {
        return;
    }
    shifting_ = true;
    shift_end_ = t + cycles_to_ns(uint64_t{shift_bits_} << (BR.get(cr1_) + 1), kernel_hz_());
}

void Stm32f0Spi::finish_frame(Time t) {
    const unsigned bits = shift_bits_;
    const bool lsb_first = LSBFIRST.on(cr1_);
    const uint32_t wire = lsb_first ? reverse_bits(shift_, bits) : shift_;
    const unsigned mode = (CPOL.on(cr1_) ? 2u : 0u) | (CPHA.on(cr1_) ? 1u : 0u);
    const uint32_t miso_wire = (exchange ? exchange(t, wire, bits, mode) : 0u) & low_mask(bits);
    const uint32_t miso = lsb_first ? reverse_bits(miso_wire, bits) : miso_wire;
    const unsigned crc_width = CRCL.on(cr1_) ? 16 : 8;
    if (shifting_crc_) {
        // 28.5.12: the received CRC is checked against RXCRCR, and lands in the RXFIFO as data does.
        if (CRCEN.on(cr1_) && miso_wire != (rxcrc_ & low_mask(crc_width))) crcerr_ = true;
        cr1_ &= ~CRCNEXT.bit();
        crc_sent_ = true;
    } else if (CRCEN.on(cr1_)) {
        txcrc_ = crc_step(txcrc_, wire, bits, crcpr_, crc_width);
        rxcrc_ = crc_step(rxcrc_, miso_wire, bits, crcpr_, crc_width);
    }
    // A transmit-only line (BIDIMODE with BIDIOE) receives nothing.
    if (!(BIDIMODE.on(cr1_) && BIDIOE.on(cr1_))) {
        const unsigned bytes = bits > 8 ? 2 : 1;
        if (ovr_ || rxf_.size() + bytes > kFifoBytes) {
            ovr_ = true;  // 28.5.10: the new frame is lost, the RXFIFO keeps what it had
        } else {
            rxf_.push_back(static_cast<uint8_t>(miso));
            if (bytes == 2) rxf_.push_back(static_cast<uint8_t>(miso >> 8));
        }
    }
    start_next(t);
}

// 28.5.10: a master whose NSS input goes low (SSI = 0 with SSM, or the NSS pin with SSM = 0
// and SSOE = 0) takes a mode fault: MODF, SPE and MSTR cleared, the frame abandoned.
void Stm32f0Spi::check_mode_fault(Time now) {
    if (!SPE.on(cr1_) || !MSTR.on(cr1_) || modf_) return;
    const bool nss_low = SSM.on(cr1_) ? !SSI.on(cr1_) : (!SSOE.on(cr2_) && nss_input_low && nss_input_low());
    if (!nss_low) return;
    modf_ = true;
    modf_sr_seen_ = false;
    cr1_ &= ~(SPE.bit() | MSTR.bit());
    shifting_ = shifting_crc_ = false;
    shift_end_ = kNever;
    if (sink_.recording()) sink_.event(now, "spi_modf", std::string(name_) + ": NSS low in master mode");
}

void Stm32f0Spi::push_tx(uint32_t frame, unsigned bytes, Time now) {
    if (txf_.size() + bytes > kFifoBytes) {
        sink_.guest_error(now, DR, std::string(name_) + "_DR written with the TXFIFO full; data lost");
        return;
    }
    txf_.push_back(static_cast<uint8_t>(frame));
    if (bytes == 2) txf_.push_back(static_cast<uint8_t>(frame >> 8));
    if (!shifting_) start_next(now);
}

uint32_t Stm32f0Spi::pop_rx(unsigned bytes) {
    uint32_t v = 0;
    for (unsigned i = 0; i < bytes && !rxf_.empty(); ++i) {
        v |= uint32_t{rxf_.front()} << (8 * i);
        rxf_.pop_front();
    }
    return v;
}

void Stm32f0Spi::on_event(Time t) {
    advance(t);
    update();
}

void Stm32f0Spi::update() {
    const bool errors = ovr_ || modf_ || crcerr_;
    drive_irq((TXEIE.on(cr2_) && txe()) || (RXNEIE.on(cr2_) && rxne()) || (ERRIE.on(cr2_) && errors));
    if (shifting_) sched_.at(event_, shift_end_);
    else sched_.cancel(event_);
}

uint32_t Stm32f0Spi::peek(uint32_t offset, Time now) {
    advance(now);
    update();
    if (offset == DR) {
        uint32_t v = 0;
        for (size_t i = 0; i < 2 && i < rxf_.size(); ++i) v |= uint32_t{rxf_[i]} << (8 * i);
        return v;
    }
    if (offset == SR) return status();
    return read(offset, 4, now);
}

uint32_t Stm32f0Spi::read(uint32_t offset, unsigned size, Time now) {
    advance(now);
    uint32_t v = 0;
    switch (offset) {
    case CR1: v = kCr1.read(cr1_); break;
    case CR2: v = kCr2.read(cr2_); break;
    case SR:
        v = kSr.read(status());
        if (modf_) modf_sr_seen_ = true;
        if (ovr_ && ovr_dr_read_) ovr_ = ovr_dr_read_ = false;  // DR read, then SR read (28.5.10)
        break;
    case DR:
        // A byte access takes one byte of the RXFIFO; a half-word two (two packed frames of
        // up to 8 bits, or one larger frame), first received in the low byte (28.5.9).
        v = pop_rx(size == 1 ? 1 : 2);
        if (ovr_) ovr_dr_read_ = true;
        break;
    case CRCPR: v = kCrcpr.read(crcpr_); break;
    case RXCRCR: v = kRxcrcr.read(rxcrc_ & low_mask(CRCL.on(cr1_) ? 16 : 8)); break;
    case TXCRCR: v = kTxcrcr.read(txcrc_ & low_mask(CRCL.on(cr1_) ? 16 : 8)); break;
    case I2SCFGR: v = kI2scfgr.read(i2scfgr_); break;
    case I2SPR: v = kI2spr.read(i2spr_); break;
    default: sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset"); break;
    }
    update();
    return v;
}

void Stm32f0Spi::write(uint32_t offset, unsigned size, uint32_t v, Time now) {
    advance(now);
    switch (offset) {
    case CR1: {
        const uint32_t old = cr1_;
        uint32_t next = kCr1.write(old, v);
        if (modf_ && modf_sr_seen_) modf_ = modf_sr_seen_ = false;  // SR access, then a CR1 write
        const bool busy = shifting_ || (master_running() && !txf_.empty());
        const uint32_t timing = BR.mask() | CPOL.mask() | CPHA.mask() | LSBFIRST.mask();
        if (busy && ((old ^ next) & timing))
            sink_.guest_error(now, offset, std::string(name_) + "_CR1: BR, CPOL, CPHA or LSBFIRST changed during a transfer (RM0091 28.9.1)");
        if (SPE.on(old) && ((old ^ next) & (CRCEN.mask() | CRCL.mask())))
            sink_.guest_error(now, offset, std::string(name_) + "_CR1: CRCEN or CRCL changed with SPE = 1 (RM0091 28.9.1)");
        if (CRCEN.on(next) && !CRCEN.on(old)) rxcrc_ = txcrc_ = 0;  // 28.9.6-28.9.7: reset when CRCEN is set
        if (CRCNEXT.on(next) && !CRCNEXT.on(old)) crc_sent_ = false;
        if (SPE.on(old) && !SPE.on(next) && shifting_) {
            sink_.guest_error(now, offset, std::string(name_) + "_CR1: SPE cleared while BSY; the frame is cut (RM0091 28.5.8)");
            shifting_ = shifting_crc_ = false;
            shift_end_ = kNever;
        }
        cr1_ = next;
        if (SPE.on(cr1_) && !MSTR.on(cr1_)) report_once(slave_reported_, now, offset, "slave mode not modelled; no frame moves");
        check_mode_fault(now);
        if (!shifting_) start_next(now);
        break;
    }
    case CR2: {
        uint32_t next = kCr2.write(cr2_, v);
        if (DS.get(next) < kDsMin) next = DS.put(next, 7);
        if (FRF.on(next)) report_once(ti_reported_, now, offset, "TI frame format: NSS pulses and FRE not modelled; frames shift as in Motorola mode");
        if (SSOE.on(next) || NSSP.on(next))
            report_once(nss_reported_, now, offset, "NSS output (SSOE, NSSP) does not reach a pin; a device's chip select is a GPIO output");
        if ((LDMA_RX.on(next) || LDMA_TX.on(next)))
            report_once(ldma_reported_, now, offset, "LDMA_RX/LDMA_TX (odd DMA counts with packing) not modelled");
        cr2_ = next;
        check_mode_fault(now);
        break;
    }
    case SR:
        if (modf_) modf_sr_seen_ = true;
        crcerr_ = CRCERR.on(kSr.write(status(), v));  // CRCERR rc_w0; the other flags are read-only
        break;
    case DR: {
        // The data come in their byte lanes; fold them back. SPIx_DR is 16 bits wide: a word
        // access reaches it as a half-word.
        const uint32_t data = size == 1 ? ((v | (v >> 8) | (v >> 16) | (v >> 24)) & 0xFFu) : ((v | (v >> 16)) & 0xFFFFu);
        if (size == 1 && data_bits() > 8)
            sink_.guest_error(now, offset, std::string(name_) + "_DR: byte write with a data size above 8 bits (RM0091 28.5.9)");
        push_tx(data, size == 1 && data_bits() <= 8 ? 1 : 2, now);
        break;
    }
    case CRCPR:
        if (SPE.on(cr1_)) sink_.guest_error(now, offset, std::string(name_) + "_CRCPR written with SPE = 1");
        crcpr_ = kCrcpr.write(crcpr_, v);
        break;
    case RXCRCR: case TXCRCR: sink_.guest_error(now, offset, std::string(name_) + " write of read-only CRC register"); break;
    case I2SCFGR:
        i2scfgr_ = kI2scfgr.write(i2scfgr_, v);
        if (I2SMOD.on(i2scfgr_)) report_once(i2s_reported_, now, offset, "I2S mode (I2SMOD) not modelled");
        break;
    case I2SPR: i2spr_ = kI2spr.write(i2spr_, v); break;
    default: sink_.guest_error(now, offset, std::string(name_) + " write of reserved offset"); break;
    }
    update();
}

}  // namespace hil
