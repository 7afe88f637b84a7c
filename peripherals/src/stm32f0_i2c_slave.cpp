// SPDX-License-Identifier: MIT
// STM32F0 I2C v2 controller, slave mode (RM0091 26.4.8, "I2C slave mode"): the own addresses
// OAR1 (7- or 10-bit, 26.7.3) and OAR2 with OA2MSK (26.7.4), the general call (GCEN), ADDR with
// ADDCODE and DIR, clock stretching (NOSTRETCH = 0: SCL held low while ADDR is set, while
// TXDR is empty before a byte to send, and between the 8th and 9th pulse of a received byte
// while RXDR is still full) or none (NOSTRETCH = 1: overrun and underrun give OVR, 26.4.15),
// TXIS/RXNE/NACKF/STOPF, the NACK bit, and slave byte control (SBC with NBYTES and RELOAD:
// TCR stretches SCL before a received byte's ACK, and counts the TXIS events of a transmitter).
// Wake-up from Stop on an address match is not modelled (the core does not stop).
//
// The master is on the bus (I2cSlavePort): it calls each step when its clocks have run, and
// waits while scl_held(); the slave tells it through `released` when software lets SCL go.
#include <cstdio>

#include "hil/stm32f0_i2c.hpp"

namespace hil {
using namespace i2c;

namespace {
constexpr uint8_t kHeader10Mask = 0x7C, kHeader10 = 0x78;  // 11110xx: a 10-bit address's header (UM10204 3.1.11)
constexpr uint8_t kReservedMask = 0x78;                       // 0000xxx and 1111xxx: reserved addresses (OA2MSK != 0)
constexpr uint8_t kUnderrunByte = 0xFF;                       // 26.4.15: sent when TXDR was not written in time
}  // namespace

void Stm32f0I2c::slave_reset() {
    slave_ = Slave::idle;
    bus_busy_ = slave_dir_ = addressed10_ = rx_pending_ = slave_involved_ = rx_overrun_ = false;
    addcode_ = header10_ = rx_shift_ = 0;
    slave_remaining_ = 0;
}

bool Stm32f0I2c::master_active(Time) { return phase_ != Phase::Idle; }

// 26.4.8, "I2C slave initialization": OA1 (7-bit OA1[7:1]) and OA2 under its mask; with
// OA2MSK != 0 the reserved addresses are never acknowledged (26.7.4).
bool Stm32f0I2c::own_address7(uint8_t a7) const {
    if (OA1EN.on(oar1_) && !OA1MODE.on(oar1_) && a7 == OA1_7.get(oar1_)) return true;
    if (!OA2EN.on(oar2_)) return false;
    const unsigned msk = OA2MSK.get(oar2_);
    if (msk && ((a7 & kReservedMask) == 0 || (a7 & kReservedMask) == kReservedMask)) return false;
    if (msk == 7) return true;  // OA2[7:1] masked: every other 7-bit address
    return static_cast<uint32_t>(a7 >> msk) == (OA2.get(oar2_) >> msk);
}

void Stm32f0I2c::bus_start(Time) {
    bus_busy_ = true;  // 26.7.7 BUSY: set when a START is detected
    if (slave_ == Slave::receiving || slave_ == Slave::transmitting) slave_ = Slave::idle;  // a repeated START
    rx_pending_ = false;
}

bool Stm32f0I2c::bus_address(Time t, uint8_t byte) {
    if (!PE.on(cr1_)) return false;
    if (slave_ == Slave::header10) {  // the low byte after an ACKed 10-bit header (write)
        slave_ = Slave::idle;
        if (byte != (OA1.get(oar1_) & 0xFFu)) return false;
        addressed10_ = true;
        addressed(t, false, static_cast<uint8_t>(header10_ >> 1));
        return true;
    }
    const uint8_t a7 = byte >> 1;
    const bool rd = byte & 1u;
    if ((a7 & kHeader10Mask) == kHeader10) {
        if (!OA1EN.on(oar1_) || !OA1MODE.on(oar1_) || (a7 & 3u) != (OA1.get(oar1_) >> 8)) return false;
        if (!rd) {
            header10_ = byte;
            slave_ = Slave::header10;
            return true;
        }
        // 26.4.8 (10-bit addressing): after the full address with the write bit, a repeated
        // START and the header with the read bit address the slave as a transmitter.
        if (!addressed10_ || static_cast<uint8_t>(header10_ | 1u) != byte) return false;
        addressed(t, true, a7);
        return true;
    }
    addressed10_ = false;
    if (a7 == 0) {  // the general call address (26.4.8), acknowledged only with GCEN; 0x01 is the START byte
        if (rd || !GCEN.on(cr1_)) return false;
        addressed(t, false, 0);
        return true;
    }
    if (!own_address7(a7)) return false;
    addressed(t, rd, a7);
    return true;
}

// An address match: ADDR with ADDCODE and DIR (26.7.7); the NACK bit clears (26.7.2).
void Stm32f0I2c::addressed(Time t, bool read, uint8_t addcode) {
    slave_ = read ? Slave::transmitting : Slave::receiving;
    slave_dir_ = read;
    addcode_ = addcode;
    slave_involved_ = true;
    isr_ |= ADDR.bit();
    cr2_ &= ~NACK.bit();
    if (sink_.recording()) {
        char msg[64];
        std::snprintf(msg, sizeof msg, "%s slave addressed ADDCODE 0x%02X %s", name_, addcode, read ? "R" : "W");
        sink_.event(t, "i2c", msg);
    }
    update_irq();
}

// TXIS for the next byte (26.4.8, slave transmitter): with SBC only NBYTES of them, then TCR
// with RELOAD.
void Stm32f0I2c::slave_request_tx(Time) {
    if (!SBC.on(cr1_)) {
        isr_ |= TXIS.bit();
    } else if (slave_remaining_ > 0) {
        --slave_remaining_;
        isr_ |= TXIS.bit();
    } else if (RELOAD.on(cr2_)) {
        isr_ |= TCR.bit();
    }
}

// A received byte reaches RXDR: RXNE; with SBC the count, and TCR (SCL held before its ACK)
// when NBYTES bytes have come with RELOAD.
void Stm32f0I2c::slave_take_rx(Time) {
    rxne_ = true;
    if (!SBC.on(cr1_)) return;
    if (slave_remaining_ > 0) --slave_remaining_;
    if (slave_remaining_ == 0 && RELOAD.on(cr2_)) isr_ |= TCR.bit();
}

void Stm32f0I2c::bus_write(Time t, uint8_t byte) {
    if (slave_ != Slave::receiving) return;
    if (!rxne_) {
        rxdr_ = byte;
        slave_take_rx(t);
    } else if (NOSTRETCH.on(cr1_)) {  // 26.4.15: overrun, the byte is lost and NACKed
        isr_ |= OVR.bit();
        rx_overrun_ = true;
        sink_.event(t, "i2c", std::string(name_) + " slave overrun (OVR): a byte came while RXDR was full, NOSTRETCH=1");
    } else {  // held in the shift register: SCL stretched before its ACK until RXDR is read
        rx_pending_ = true;
        rx_shift_ = byte;
    }
    update_irq();
}

bool Stm32f0I2c::bus_write_ack(Time) {
    if (slave_ != Slave::receiving) return false;
    if (rx_overrun_) {
        rx_overrun_ = false;
        return false;
    }
    const bool nack = NACK.on(cr2_);  // 26.7.2: NACK after the current received byte, then cleared
    cr2_ &= ~NACK.bit();
    return !nack;
}

uint8_t Stm32f0I2c::bus_read(Time t) {
    if (slave_ != Slave::transmitting) return 0xFF;  // nothing drives SDA: the pull-up
    uint8_t b = kUnderrunByte;
    if (txdr_full_) {
        b = txdr_;
        txdr_full_ = false;
    } else {
        isr_ |= OVR.bit();  // 26.4.15: underrun (NOSTRETCH=1), 0xFF goes out
        sink_.event(t, "i2c", std::string(name_) + " slave underrun (OVR): TXDR empty when a byte was due, 0xFF sent");
    }
    slave_request_tx(t);  // TXDR empty again: the next byte may be written while this one goes out
    update_irq();
    return b;
}

void Stm32f0I2c::bus_read_ack(Time, bool ack) {
    if (slave_ != Slave::transmitting) return;
    if (!ack) {  // 26.4.8: NACKF, and the slave releases the lines for the master's STOP or RESTART
        isr_ |= NACKF.bit();
        slave_ = Slave::idle;
    }
    update_irq();
}

void Stm32f0I2c::bus_stop(Time) {
    bus_busy_ = false;
    if (slave_involved_) isr_ |= STOPF.bit();  // 26.7.7: STOPF when the peripheral took part in the transfer
    slave_involved_ = false;
    slave_ = Slave::idle;
    addressed10_ = rx_pending_ = rx_overrun_ = false;
    cr2_ &= ~NACK.bit();
    update_irq();
}

// Where the slave stretches SCL (NOSTRETCH = 0): ADDR set, TCR (SBC reload), a received byte
// waiting for RXDR, or nothing in TXDR for the byte the master is about to read.
bool Stm32f0I2c::slave_holds() const {
    if (!PE.on(cr1_) || NOSTRETCH.on(cr1_) || slave_ == Slave::idle || slave_ == Slave::header10) return false;
    if (ADDR.on(isr_) || TCR.on(isr_)) return true;
    if (slave_ == Slave::receiving) return rx_pending_;
    return !txdr_full_;
}

bool Stm32f0I2c::scl_held(Time) {
    master_waiting_ = slave_holds();
    return master_waiting_;
}

void Stm32f0I2c::slave_release(Time t) {
    if (!master_waiting_ || slave_holds()) return;
    master_waiting_ = false;
    if (released) released(t);
}

// ADDRCF (26.7.8): the slave's transfer begins; SBC's NBYTES is what the ADDR routine programmed.
void Stm32f0I2c::slave_address_cleared(Time t) {
    if (slave_ == Slave::idle || slave_ == Slave::header10) return;
    if (SBC.on(cr1_)) slave_remaining_ = NBYTES.get(cr2_);
    if (slave_ == Slave::transmitting && !txdr_full_) slave_request_tx(t);
}

// A CR2 write during a slave transfer: a non-zero NBYTES after TCR carries it on (26.4.8,
// slave byte control).
bool Stm32f0I2c::slave_write_cr2(uint32_t v, Time now) {
    if ((slave_ != Slave::receiving && slave_ != Slave::transmitting) || !TCR.on(isr_) || NBYTES.get(v) == 0) return false;
    isr_ &= ~TCR.bit();
    slave_remaining_ = NBYTES.get(v);
    if (slave_ == Slave::transmitting && !txdr_full_) slave_request_tx(now);
    return true;
}

// 26.7.3, 26.7.4: OA1/OA1MODE only while OA1EN = 0, OA2/OA2MSK only while OA2EN = 0.
void Stm32f0I2c::write_oar(uint32_t offset, uint32_t v, Time now) {
    if (offset == OAR1) {
        const uint32_t addr = OA1.mask() | OA1MODE.mask();
        if (OA1EN.on(oar1_) && (v & addr) != (oar1_ & addr)) {
            sink_.guest_error(now, offset, std::string(name_) + "_OAR1: OA1/OA1MODE written while OA1EN=1 (RM0091 26.7.3); kept");
            v = (v & ~addr) | (oar1_ & addr);
        }
        oar1_ = kOar1.write(oar1_, v);
        return;
    }
    const uint32_t addr = OA2.mask() | OA2MSK.mask();
    if (OA2EN.on(oar2_) && (v & addr) != (oar2_ & addr)) {
        sink_.guest_error(now, offset, std::string(name_) + "_OAR2: OA2/OA2MSK written while OA2EN=1 (RM0091 26.7.4); kept");
        v = (v & ~addr) | (oar2_ & addr);
    }
    oar2_ = kOar2.write(oar2_, v);
}

}  // namespace hil
