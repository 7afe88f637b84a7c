// SPDX-License-Identifier: MIT
// STM32F0 I2C v2 controller, master mode: START/address (7- or 10-bit)/NBYTES/RELOAD/
// AUTOEND/STOP, TXIS/TXE/RXNE/TC/TCR/NACKF/STOPF/BUSY with bus timing from TIMINGR, clock
// stretching while RXDR is full or a reload is pending, the bus timeout, arbitration loss
// and bus errors from a disturbed bus, and the combined interrupt line.
// RM0091 section 26 (26.4.8 master mode, 26.4.9 timing, 26.4.15 errors, 26.7 registers).
#include "hil/stm32f0_i2c.hpp"

#include <algorithm>

#include <cstdio>

namespace hil {
using namespace i2c;

namespace {
// Clock cycles of I2CCLK spent synchronising SCL edges (tSYNC1 + tSYNC2 >= 4 tI2CCLK, RM0091 26.4.9).
constexpr uint32_t kSyncCycles = 4;
constexpr unsigned kBitsPerByte = 9;  // 8 data bits and the ACK
}  // namespace

Stm32f0I2c::Stm32f0I2c(const char *name, EventSink &sink, Scheduler &sched, I2cBus &bus, IrqFn irq,
                       std::function<uint64_t()> kernel_hz)
    : TimedBlock(name, sink, sched, std::move(irq), std::move(kernel_hz)), bus_(bus) {
    reset(0);
}

void Stm32f0I2c::reset(Time) {
    cr1_ = kCr1.reset();
    cr2_ = kCr2.reset();
    oar1_ = kOar1.reset();
    oar2_ = kOar2.reset();
    timingr_ = kTimingr.reset();
    timeoutr_ = kTimeoutr.reset();
    isr_ = 0;  // TXE, the reset's one, is derived from TXDR
    phase_ = Phase::Idle;
    phase_end_ = kNever;
    enabled_at_ = kNever;
    target_ = nullptr;
    remaining_ = 0;
    txdr_full_ = rxne_ = false;
    txdr_ = shift_ = rxdr_ = held_ = 0;
    slave_reset();
    master_waiting_ = false;
    sched_.cancel(event_);
    drive_irq(false);
}

Time Stm32f0I2c::scl_period() const {
    const uint64_t presc = PRESC.get(timingr_) + 1;
    const uint64_t cycles = (SCLL.get(timingr_) + 1 + SCLH.get(timingr_) + 1) * presc + kSyncCycles;
    return cycles_to_ns(cycles, kernel_hz_());
}

// SCL periods of the address phase: the START, then one byte for a 7-bit address. A 10-bit
// address (26.4.8, figure 283) is the header 11110xx0 and the low address byte; a 10-bit
// read repeats START and the header with the read bit, unless HEAD10R asks for the header only.
unsigned Stm32f0I2c::address_clocks() const {
    if (!ADD10.on(cr2_)) return 1 + kBitsPerByte;
    if (!RD_WRN.on(cr2_)) return 1 + 2 * kBitsPerByte;
    return HEAD10R.on(cr2_) ? 1 + kBitsPerByte : 1 + 2 * kBitsPerByte + 1 + kBitsPerByte;
}

void Stm32f0I2c::begin_address(Time now) {
    isr_ &= ~(TC.bit() | TCR.bit());
    remaining_ = NBYTES.get(cr2_);
    phase_ = Phase::Address;
    phase_start_ = bus_.sda_free_at(now);  // once SDA is free to fall
    if (phase_start_ > now)
        sink_.event(now, "i2c", std::string(name_) + " START waits: the bus is not free (SDA held low, or another master's)");
    phase_end_ = phase_start_ + address_clocks() * scl_period();
    // The bench's bus analyser decodes 7-bit frames; a 10-bit one shows in the event log.
    const uint8_t addr = static_cast<uint8_t>((SADD.get(cr2_) >> 1) & 0x7F);
    if (on_address && !ADD10.on(cr2_)) on_address(now, addr, RD_WRN.on(cr2_));
}

// 26.4.8: with RELOAD, writing a non-zero NBYTES after TCR carries the transfer on in the
// same direction, with no new START.
void Stm32f0I2c::continue_after_reload(Time now) {
    isr_ &= ~TCR.bit();
    remaining_ = NBYTES.get(cr2_);
    if (RD_WRN.on(cr2_)) {
        start_byte(Phase::Receive, now);
    } else {
        next_tx(now);
    }
}

// TIMEOUTR with TIMOUTEN and TIDLE=0 (RM0091 26.4.11): SCL low for longer than
// (TIMEOUTA + 1) x 2048 I2CCLK periods is a bus timeout; kNever when detection is off.
Time Stm32f0I2c::scl_low_limit() const {
    if (!TIMOUTEN.on(timeoutr_) || TIDLE.on(timeoutr_)) return kNever;
    return cycles_to_ns((TIMEOUTA.get(timeoutr_) + 1ull) * 2048ull, kernel_hz_());
}

// A byte of `p` (Send or Receive) from t; a target that stretches SCL past the limit
// ends it in a bus timeout instead.
void Stm32f0I2c::start_byte(Phase p, Time t) {
    const Time limit = scl_low_limit();
    const Time released = target_ ? std::max(t, target_->hold_scl_until(t)) : t;
    if (limit != kNever && released - t > limit) {
        phase_ = Phase::SclLow;
        phase_end_ = t + limit;
        return;
    }
    phase_ = p;
    phase_start_ = released;
    phase_end_ = released + kBitsPerByte * scl_period();
}

// The master holds SCL low until software acts (TXDR, RXDR, CR2); the timeout watches that too.
void Stm32f0I2c::wait_for_software(Phase p, Time t) {
    phase_ = p;
    const Time limit = scl_low_limit();
    phase_end_ = limit == kNever ? kNever : t + limit;
}

// 26.4.14 / 26.7.7: TIMEOUT is set and, in master mode, a STOP is sent.
void Stm32f0I2c::bus_timeout(Time t) {
    sink_.event(t, "i2c", std::string(name_) + " bus timeout: SCL low past TIMEOUTA");
    isr_ |= TIMEOUT.bit();
    begin_stop(t);
}

// 26.4.15: ARLO (a 1 sent, a 0 sampled) releases SDA and SCL, clears START and leaves the
// controller in slave mode: no STOP, no STOPF. For BERR the manual names no action of the
// master's; modelled the same way, conservatively: the transfer is lost and the bus let go,
// as after the STOP the out-of-place condition may have been. Either wakes ERRIE.
void Stm32f0I2c::line_fault(I2cBus::LineFault f, Time t) {
    const bool arlo = f == I2cBus::LineFault::arbitration_lost;
    sink_.event(t, "i2c", std::string(name_) + (arlo ? " arbitration lost (ARLO): SDA low while sending a 1"
                                                      : " bus error (BERR): START or STOP out of place"));
    isr_ |= arlo ? ARLO.bit() : BERR.bit();
    isr_ &= ~TXIS.bit();
    cr2_ &= ~START.bit();
    if (target_) target_->stop(t);
    target_ = nullptr;
    phase_ = Phase::Idle;
    phase_end_ = kNever;
}

void Stm32f0I2c::begin_stop(Time t) {
    isr_ &= ~TXIS.bit();
    phase_ = Phase::Stopping;
    phase_end_ = t + scl_period();
}

void Stm32f0I2c::start_send(Time at) {
    shift_ = txdr_;
    txdr_full_ = false;
    if (remaining_ > 1) isr_ |= TXIS.bit();  // TXDR empty and another byte is due
    start_byte(Phase::Send, at);
}

// Transmitter: the next byte from TXDR, a request for one (TXIS), or the end of the transfer.
void Stm32f0I2c::next_tx(Time t) {
    if (remaining_ == 0) {
        end_of_transfer(t);
    } else if (txdr_full_) {
        start_send(t);
    } else {
        isr_ |= TXIS.bit();
        wait_for_software(Phase::WaitTx, t);
    }
}

void Stm32f0I2c::end_of_transfer(Time t) {
    if (RELOAD.on(cr2_)) {  // 26.7.2: AUTOEND has no effect while RELOAD is set
        isr_ |= TCR.bit();  // SCL stretched low until software writes a new NBYTES
        wait_for_software(Phase::WaitTcr, t);
    } else if (AUTOEND.on(cr2_)) {
        begin_stop(t);
    } else {
        isr_ |= TC.bit();  // SCL stretched low until software writes START or STOP
        wait_for_software(Phase::WaitTc, t);
    }
}

void Stm32f0I2c::finish_phase(Time t) {
    phase_end_ = kNever;
    if (phase_ == Phase::Address || phase_ == Phase::Send || phase_ == Phase::Receive) {
        const I2cBus::LineFault f = bus_.disturbed(phase_start_, t);
        if (f != I2cBus::LineFault::none) {
            line_fault(f, t);
            return;
        }
    }
    switch (phase_) {
    case Phase::Address: {
        cr2_ &= ~START.bit();  // cleared by hardware after the address is sent
        const bool rd = RD_WRN.on(cr2_);
        const bool ten = ADD10.on(cr2_);
        const uint16_t addr = ten ? static_cast<uint16_t>(SADD.get(cr2_)) : static_cast<uint16_t>((SADD.get(cr2_) >> 1) & 0x7F);
        target_ = ten ? bus_.find10(addr) : bus_.find(static_cast<uint8_t>(addr));
        const bool ack = target_ && target_->start(t, rd);
        if (sink_.recording()) {
            char msg[64];
            std::snprintf(msg, sizeof msg, "%s addr%s 0x%0*X %s %s", name_, ten ? "10" : "", ten ? 3 : 2, addr, rd ? "R" : "W",
                          ack ? "ACK" : "NACK");
            sink_.event(t, "i2c", msg);
        }
        if (!ack) {
            isr_ |= NACKF.bit();  // RM0091 26.4.8: a NACK ends the transfer with an automatic STOP
            begin_stop(t);
        } else if (remaining_ == 0) {
            end_of_transfer(t);
        } else if (rd) {
            start_byte(Phase::Receive, t);
        } else {
            next_tx(t);
        }
        return;
    }
    case Phase::Send: {
        const bool ack = target_->write(t, shift_);
        --remaining_;
        if (!ack) {
            isr_ |= NACKF.bit();
            begin_stop(t);
        } else {
            next_tx(t);
        }
        return;
    }
    case Phase::Receive: {
        const uint8_t b = target_->read(t);
        if (rxne_) {  // RXDR still full: the byte waits in the shift register, SCL is stretched
            held_ = b;
            wait_for_software(Phase::Held, t);
            return;
        }
        rxdr_ = b;
        rxne_ = true;
        if (--remaining_ > 0) start_byte(Phase::Receive, t);
        else end_of_transfer(t);
        return;
    }
    case Phase::Stopping:
        if (target_) target_->stop(t);
        target_ = nullptr;
        isr_ |= STOPF.bit();
        cr2_ &= ~STOP.bit();
        phase_ = Phase::Idle;
        return;
    case Phase::WaitTx:
    case Phase::Held:
    case Phase::WaitTc:
    case Phase::WaitTcr:
    case Phase::SclLow:  // the limit passed with SCL still low
        bus_timeout(t);
        return;
    case Phase::Idle:
        return;
    }
}

// 26.7.7 BUSY: set when a START is detected, cleared by a STOP or PE = 0; a disabled
// controller detects nothing, so a START made before PE was set is not seen.
bool Stm32f0I2c::foreign_busy(Time now) const {
    const Time start = bus_.foreign_start_at(now);
    return start != kNever && enabled_at_ != kNever && start >= enabled_at_;
}

void Stm32f0I2c::advance(Time now) {
    while (phase_end_ <= now) finish_phase(phase_end_);
}

void Stm32f0I2c::on_event(Time t) {
    advance(t);
    update_irq();
    schedule();
}

void Stm32f0I2c::update_irq() {
    const uint32_t s = isr_ | (rxne_ ? RXNE.bit() : 0);
    const bool level = PE.on(cr1_) &&
                       ((TXIS.on(s) && TXIE.on(cr1_)) || (RXNE.on(s) && RXIE.on(cr1_)) || (ADDR.on(s) && ADDRIE.on(cr1_)) ||
                        (NACKF.on(s) && NACKIE.on(cr1_)) || (STOPF.on(s) && STOPIE.on(cr1_)) ||
                        ((TC.on(s) || TCR.on(s)) && TCIE.on(cr1_)) ||
                        ((s & (BERR.mask() | ARLO.mask() | OVR.mask() | TIMEOUT.mask())) && ERRIE.on(cr1_)));
    drive_irq(level);
}

void Stm32f0I2c::schedule() {
    if (phase_end_ == kNever) sched_.cancel(event_);
    else sched_.at(event_, phase_end_);
}

// Every phase of a transfer ends at a scheduled event (schedule()); reading RXDR takes the byte.
bool Stm32f0I2c::read_is_stable(uint32_t offset, Time, Time &) {
    switch (offset) {
    case CR1: case CR2: case OAR1: case OAR2: case TIMINGR: case TIMEOUTR: case ISR: case ICR: case PECR: case TXDR:
        return true;
    default: return false;
    }
}

uint32_t Stm32f0I2c::peek(uint32_t offset, Time now) { return offset == RXDR ? rxdr_ : read(offset, 4, now); }

uint32_t Stm32f0I2c::read(uint32_t offset, unsigned, Time now) {
    advance(now);
    uint32_t v = 0;
    switch (offset) {
    case CR1: v = kCr1.read(cr1_); break;
    case CR2: v = kCr2.read(cr2_); break;
    case OAR1: v = kOar1.read(oar1_); break;
    case OAR2: v = kOar2.read(oar2_); break;
    case TIMINGR: v = kTimingr.read(timingr_); break;
    case TIMEOUTR: v = kTimeoutr.read(timeoutr_); break;
    case ISR:
        v = kIsr.read(isr_ | (txdr_full_ ? 0 : TXE.bit()) | (rxne_ ? RXNE.bit() : 0) |
                      (phase_ != Phase::Idle || bus_busy_ || foreign_busy(now) ? BUSY.bit() : 0) |
                      (slave_dir_ ? DIR.bit() : 0) | ADDCODE.put(0, addcode_));
        break;
    case ICR: v = kIcr.read(0); break;
    case PECR: v = kPecr.read(0); break;  // PEC not modelled
    case RXDR:
        v = kRxdr.read(rxdr_);
        rxne_ = false;
        if (phase_ == Phase::Held) {  // release SCL: the held byte moves into RXDR
            rxdr_ = held_;
            rxne_ = true;
            if (--remaining_ > 0) {
                start_byte(Phase::Receive, now);
            } else {
                end_of_transfer(now);
            }
        } else if (rx_pending_) {  // slave: the byte held before its ACK moves in, SCL goes
            rx_pending_ = false;
            rxdr_ = rx_shift_;
            slave_take_rx(now);
            slave_release(now);
        }
        break;
    case TXDR: v = kTxdr.read(txdr_); break;
    default: sink_.guest_error(now, offset, std::string(name_) + " read of reserved offset"); break;
    }
    update_irq();
    schedule();
    return v;
}

void Stm32f0I2c::write(uint32_t offset, unsigned, uint32_t v, Time now) {
    advance(now);
    switch (offset) {
    case CR1: {
        const bool was_on = PE.on(cr1_);
        cr1_ = kCr1.write(cr1_, v);
        if (!was_on && PE.on(cr1_)) enabled_at_ = now;
        if (!PE.on(cr1_)) enabled_at_ = kNever;
        if (was_on && !PE.on(cr1_)) {
            // RM0091 26.4.5: software reset releases the lines and clears the state flags.
            isr_ = 0;
            txdr_full_ = rxne_ = false;
            phase_ = Phase::Idle;
            phase_end_ = kNever;
            target_ = nullptr;
            slave_reset();
        }
        if (SBC.on(cr1_) && NOSTRETCH.on(cr1_))  // 26.4.8: slave byte control is not compatible with NOSTRETCH
            sink_.guest_error(now, offset, std::string(name_) + "_CR1: SBC set with NOSTRETCH=1 (RM0091 26.4.8: not allowed)");
        if (DNF.get(cr1_) || PECEN.on(cr1_))
            sink_.unmodelled(now, offset, std::string(name_) + "_CR1: digital filter/PEC not modelled");
        slave_release(now);  // PE off or NOSTRETCH on: SCL is let go
        break;
    }
    case CR2: {
        if (!PE.on(cr1_)) { cr2_ = kCr2.write(cr2_, v & ~(START.bit() | STOP.bit())); break; }
        cr2_ = kCr2.write(cr2_, v);
        if (slave_write_cr2(v, now)) {
            slave_release(now);
        } else if (phase_ == Phase::WaitTcr && NBYTES.get(v) != 0) {
            continue_after_reload(now);
        } else if (START.on(v) && (phase_ == Phase::Idle || phase_ == Phase::WaitTc)) {
            begin_address(now);
        } else if (STOP.on(v) && phase_ == Phase::WaitTc) {
            isr_ &= ~TC.bit();
            begin_stop(now);
        } else if (START.on(v) || STOP.on(v)) {
            sink_.unmodelled(now, offset, std::string(name_) + "_CR2: START/STOP while a byte is in flight not modelled");
        }
        break;
    }
    case OAR1: case OAR2: write_oar(offset, v, now); break;
    case TIMINGR:
        if (PE.on(cr1_)) sink_.guest_error(now, offset, std::string(name_) + "_TIMINGR written while PE=1 (RM0091: configure with PE=0)");
        timingr_ = kTimingr.write(timingr_, v);
        break;
    case TIMEOUTR:
        timeoutr_ = kTimeoutr.write(timeoutr_, v);
        if (TIMOUTEN.on(v) && TIDLE.on(v))
            sink_.unmodelled(now, offset, std::string(name_) + "_TIMEOUTR.TIDLE: the bus idle timeout is not modelled");
        if (TEXTEN.on(v))
            sink_.unmodelled(now, offset, std::string(name_) + "_TIMEOUTR.TEXTEN: the cumulative clock-low timeout is not modelled");
        break;
    case ISR:
        // TXE may be set by software to flush TXDR; TXIS only with NOSTRETCH (RM0091 26.7.7),
        // to raise a TXIS event.
        if (TXE.on(v)) txdr_full_ = false;
        if (TXIS.on(v) && NOSTRETCH.on(cr1_)) isr_ |= TXIS.bit();
        break;
    case ICR: {
        const bool addr_cleared = ADDR.on(isr_) && ADDR.on(v);
        isr_ &= ~(v & kIcr.bits(Access::w));  // each ICR bit clears the ISR flag at its place
        if (addr_cleared) {
            slave_address_cleared(now);
            slave_release(now);
        }
        break;
    }
    case TXDR:
        if (txdr_full_) {  // RM0091 26.7.11: TXDR is written only when TXE=1
            sink_.guest_error(now, offset, std::string(name_) + "_TXDR written while TXE=0; byte lost");
            break;
        }
        txdr_ = static_cast<uint8_t>(kTxdr.write(txdr_, v));
        txdr_full_ = true;
        isr_ &= ~TXIS.bit();
        if (phase_ == Phase::WaitTx) start_send(now);
        slave_release(now);  // a slave transmitter waiting for its byte
        break;
    case RXDR: case PECR: sink_.guest_error(now, offset, std::string(name_) + " write of read-only register"); break;
    default: sink_.guest_error(now, offset, std::string(name_) + " write of reserved offset"); break;
    }
    update_irq();
    schedule();
}

}  // namespace hil
