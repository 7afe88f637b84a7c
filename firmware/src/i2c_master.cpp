// SPDX-License-Identifier: MIT
// I2C master transfers on the sensor bus: RM0091 §26.4.8 (master transmitter/receiver),
// §26.4.5 (software reset).
#include "i2c_master.hpp"

#include "board.hpp"
#include "bounded_wait.hpp"
#include "cortex_m.hpp"
#include "regs/dma.hpp"
#include "regs/i2c.hpp"

namespace {

using i2c::Cr1;
using i2c::Cr2;
using i2c::Icr;
using i2c::Isr;

// One byte at 400 kHz lasts 22.5 us (~1100 cycles at 48 MHz); the longest single
// wait (address + sub-address until TC) is ~50 us. A poll costs >= 8 cycles, so
// 10000 polls allow >= 1.6 ms: >30x margin, and a dead bus still leaves most of
// the 5 ms period.
constexpr uint32_t kFlagWaitIterations = 10'000;
// PE must read back 0 before it is set again (RM0091 §26.4.5: >= 3 APB cycles).
constexpr uint32_t kResetWaitIterations = 100;

// RM0091 §26.4 table "Examples of timings settings for fI2CCLK = 8 MHz", Fm 400 kHz.
constexpr reg::Bits<i2c::Timingr> kTiming400kHzAt8MHz =
    i2c::Timingr::PRESC::of(0x0) | i2c::Timingr::SCLDEL::of(0x3) | i2c::Timingr::SDADEL::of(0x1) |
    i2c::Timingr::SCLH::of(0x03) | i2c::Timingr::SCLL::of(0x09);
static_assert(kTiming400kHzAt8MHz.raw() == 0x00310309, "TIMINGR for 400 kHz at 8 MHz");
// The same table for fI2CCLK = 48 MHz, Fm 400 kHz: I2C2 runs from PCLK.
constexpr reg::Bits<i2c::Timingr> kTiming400kHzAt48MHz =
    i2c::Timingr::PRESC::of(0x5) | i2c::Timingr::SCLDEL::of(0x3) | i2c::Timingr::SDADEL::of(0x3) |
    i2c::Timingr::SCLH::of(0x03) | i2c::Timingr::SCLL::of(0x09);
static_assert(kTiming400kHzAt48MHz.raw() == 0x50330309, "TIMINGR for 400 kHz at 48 MHz");

// I2C1's kernel clock is HSI (RCC_CFGR3.I2C1SW reset value), I2C2's is PCLK (RM0091 §6.2).
static_assert(board::kPclkHz == 48'000'000, "I2C2's TIMINGR is for a 48 MHz PCLK");
constexpr reg::Bits<i2c::Timingr> kTiming400kHz = board::kSensorI2c == 1 ? kTiming400kHzAt8MHz : kTiming400kHzAt48MHz;

i2c::Registers &sensor_bus() { return i2c::regs(board::kSensorI2c); }

constexpr reg::Bits<Icr> kClearAll =
    Icr::NACKCF | Icr::STOPCF | Icr::BERRCF | Icr::ARLOCF | Icr::OVRCF | Icr::ADDRCF;

// Waits for any of `flags`; an error flag ends the wait early with its error.
I2cError wait_flag(reg::Bits<Isr> flags) {
    auto &bus = sensor_bus();
    I2cError result = I2cError::Timeout;
    wait_until(
        [&] {
            const reg::Bits<Isr> isr = bus.isr.read();
            if (isr.any(Isr::NACKF)) result = I2cError::Nack;
            else if (isr.any(Isr::BERR)) result = I2cError::BusError;
            else if (isr.any(Isr::ARLO)) result = I2cError::ArbitrationLost;
            else if (isr.any(flags)) result = I2cError::None;
            else return false;
            return true;
        },
        kFlagWaitIterations);
    return result;
}

I2cError wait_bus_free() {
    auto &bus = sensor_bus();
    return wait_until([&] { return !bus.isr.read().any(Isr::BUSY); }, kFlagWaitIterations) ? I2cError::None
                                                                                             : I2cError::BusBusy;
}

I2cError wait_stop_and_clear() {
    const I2cError e = wait_flag(Isr::STOPF);
    if (e == I2cError::None) sensor_bus().icr.write(Icr::STOPCF);
    return e;
}

reg::Bits<Cr2> transfer(uint8_t address7, unsigned nbytes) {
    return Cr2::SADD7::of(address7) | Cr2::NBYTES::of(nbytes) | Cr2::START;
}

}  // namespace

void I2cMaster::init() {
    auto &bus = sensor_bus();
    // TIMINGR may only change while the peripheral is disabled (RM0091 §26.7.5).
    bus.cr1.clear(Cr1::PE);
    wait_until([&] { return !bus.cr1.read().any(Cr1::PE); }, kResetWaitIterations);
    bus.timingr.write(kTiming400kHz);
    bus.cr1.set(Cr1::PE);
}

I2cError I2cMaster::fail(I2cError error) {
    auto &bus = sensor_bus();
    ++errors_;
    // After a NACK the master sends STOP by itself (RM0091 §26.4.8); let it finish.
    if (error == I2cError::Nack) wait_until([&] { return bus.isr.read().any(Isr::STOPF); }, kFlagWaitIterations);
    bus.icr.write(kClearAll);
    // Software reset (RM0091 §26.4.5): PE = 0, check PE = 0, PE = 1. Releases the
    // lines and resets the state machine and ISR flags, so the next transfer starts clean.
    bus.cr1.clear(Cr1::PE);
    wait_until([&] { return !bus.cr1.read().any(Cr1::PE); }, kResetWaitIterations);
    bus.cr1.set(Cr1::PE);
    return error;
}

I2cError I2cMaster::write_reg(uint8_t address7, uint8_t reg, uint8_t value) {
    auto &bus = sensor_bus();
    if (const I2cError e = wait_bus_free(); e != I2cError::None) return fail(e);

    bus.cr2.write(transfer(address7, 2) | Cr2::AUTOEND);
    const uint8_t bytes[2] = {reg, value};
    for (uint8_t byte : bytes) {
        if (const I2cError e = wait_flag(Isr::TXIS); e != I2cError::None) return fail(e);
        bus.txdr.write(i2c::Txdr::TXDATA::of(byte));
    }
    if (const I2cError e = wait_stop_and_clear(); e != I2cError::None) return fail(e);
    return I2cError::None;
}

I2cError I2cMaster::read(uint8_t address7, uint8_t sub_address, uint8_t *out, unsigned n) {
    auto &bus = sensor_bus();
    if (n == 0 || n > i2c::Cr2::NBYTES::kMax) return I2cError::BadLength;
    if (const I2cError e = wait_bus_free(); e != I2cError::None) return fail(e);

    // Write phase without AUTOEND: TC is set after the sub-address, SCL is stretched.
    bus.cr2.write(transfer(address7, 1));
    if (const I2cError e = wait_flag(Isr::TXIS); e != I2cError::None) return fail(e);
    bus.txdr.write(i2c::Txdr::TXDATA::of(sub_address));
    if (const I2cError e = wait_flag(Isr::TC); e != I2cError::None) return fail(e);

    // Repeated START in read direction; AUTOEND sends NACK + STOP after the last byte.
    bus.cr2.write(transfer(address7, n) | Cr2::RD_WRN | Cr2::AUTOEND);
    for (unsigned i = 0; i < n; ++i) {
        if (const I2cError e = wait_flag(Isr::RXNE); e != I2cError::None) return fail(e);
        out[i] = static_cast<uint8_t>(i2c::Rxdr::RXDATA::get(bus.rxdr.read()));
    }
    if (const I2cError e = wait_stop_and_clear(); e != I2cError::None) return fail(e);
    return I2cError::None;
}

// ---- Interrupt and DMA driven read (RM0091 §26.4.8 master receiver, §26.4.16 DMA) ----
namespace {
constexpr unsigned kRxDmaChannel = board::dma_channel::kSensorRx;
constexpr reg::Bits<Cr1> kAsyncIrqs = Cr1::TXIE | Cr1::NACKIE | Cr1::STOPIE | Cr1::TCIE | Cr1::ERRIE;
}  // namespace

bool I2cMaster::start_read(uint8_t address7, uint8_t sub_address, uint8_t *out, unsigned n) {
    auto &bus = sensor_bus();
    if (phase_ == Phase::SubAddress || phase_ == Phase::Receive) return false;
    if (n == 0 || n > i2c::Cr2::NBYTES::kMax) {
        result_ = I2cError::BadLength;
        phase_ = Phase::Done;
        return true;
    }
    address7_ = address7;
    sub_address_ = sub_address;
    out_ = out;
    n_ = n;
    result_ = I2cError::None;
    if (bus.isr.read().any(Isr::BUSY)) {
        finish(fail(I2cError::BusBusy));
        return true;
    }
    phase_ = Phase::SubAddress;
    bus.cr1.write(Cr1::PE | kAsyncIrqs | Cr1::RXDMAEN);
    // Write phase without AUTOEND: TXIS asks for the sub-address, TC follows it.
    bus.cr2.write(transfer(address7, 1));
    return true;
}

bool I2cMaster::read_done(I2cError &result) const {
    if (phase_ != Phase::Done && phase_ != Phase::Idle) return false;
    result = result_;
    return true;
}

void I2cMaster::finish(I2cError result) {
    auto &bus = sensor_bus();
    dma::dma1().ch[kRxDmaChannel - 1].ccr.write(reg::Bits<dma::Ccr>());
    bus.cr1.write(Cr1::PE);  // interrupts and DMA requests off until the next transfer
    result_ = result;
    phase_ = Phase::Done;
}

void I2cMaster::abort() {
    cortex::CriticalSection lock;
    if (phase_ != Phase::SubAddress && phase_ != Phase::Receive) return;
    finish(fail(I2cError::Timeout));
}

void I2cMaster::on_irq() {
    auto &bus = sensor_bus();
    const reg::Bits<Isr> isr = bus.isr.read();
    if (phase_ != Phase::SubAddress && phase_ != Phase::Receive) {
        bus.cr1.write(Cr1::PE);  // nothing expected: silence the source
        return;
    }
    if (isr.any(Isr::BERR | Isr::ARLO | Isr::OVR)) {
        finish(fail(isr.any(Isr::BERR) ? I2cError::BusError : isr.any(Isr::ARLO) ? I2cError::ArbitrationLost
                                                                                  : I2cError::BusError));
        return;
    }
    if (isr.any(Isr::NACKF)) {
        // The master sends STOP by itself after a NACK (RM0091 §26.4.8); fail() waits for it.
        finish(fail(I2cError::Nack));
        return;
    }
    if (phase_ == Phase::SubAddress && isr.any(Isr::TXIS)) {
        bus.txdr.write(i2c::Txdr::TXDATA::of(sub_address_));
        return;
    }
    if (phase_ == Phase::SubAddress && isr.any(Isr::TC)) {
        auto &ch = dma::dma1().ch[kRxDmaChannel - 1];
        ch.ccr.write(reg::Bits<dma::Ccr>());  // EN = 0 before reprogramming (RM0091 §10.6.3)
        ch.cpar.write(reg::Bits<dma::Cpar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&bus.rxdr))));
        ch.cmar.write(reg::Bits<dma::Cmar>(static_cast<uint32_t>(reinterpret_cast<uintptr_t>(out_))));
        ch.cndtr.write(dma::Cndtr::NDT::of(n_));
        ch.ccr.write(dma::Ccr::MINC | dma::Ccr::EN);  // peripheral -> memory, bytes
        phase_ = Phase::Receive;
        // Repeated START in read direction; AUTOEND sends NACK + STOP after the last byte.
        bus.cr2.write(transfer(address7_, n_) | Cr2::RD_WRN | Cr2::AUTOEND);
        return;
    }
    if (isr.any(Isr::STOPF)) {
        bus.icr.write(Icr::STOPCF);
        // Every byte was moved by the DMA before the STOP: NDT has counted down to 0.
        const bool complete = phase_ == Phase::Receive &&
                              dma::Cndtr::NDT::get(dma::dma1().ch[kRxDmaChannel - 1].cndtr.read()) == 0;
        finish(complete ? I2cError::None : fail(I2cError::BusError));
    }
}
