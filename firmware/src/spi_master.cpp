// SPDX-License-Identifier: MIT
// Polled SPI master transfers: RM0091 §28.5.7 (configuration), §28.5.8 (enable), §28.5.9
// (data transmission and reception, 8-bit access to SPIx_DR), §28.5.10 (BSY).
#include "spi_master.hpp"

#include "board.hpp"
#include "bounded_wait.hpp"
#include "regs/gpio.hpp"
#include "regs/spi.hpp"

namespace spi_master {
namespace {

using spi::Cr1;
using spi::Cr2;
using spi::Sr;

// The L3GD20 takes SCK up to 10 MHz (datasheet, SPI slave timing): the fastest f_PCLK / 2^(BR+1) within it.
constexpr uint32_t kMaxSckHz = 10'000'000;
constexpr uint32_t baud_rate_code() {
    uint32_t br = 0;
    while (br < Cr1::kBrMax && board::kPclkHz / (2u << br) > kMaxSckHz) ++br;
    return br;
}
constexpr uint32_t kBaudRate = baud_rate_code();
static_assert(board::kPclkHz / (2u << kBaudRate) == 6'000'000, "SCK 6 MHz from a 48 MHz PCLK");

// One frame lasts 8 SCK periods, 64 PCLK cycles at /8; a poll is >= 4 cycles, so 1000 polls
// (>= 83 us) leave > 60x margin, and a dead bus costs a small part of the 5 ms period.
constexpr uint32_t kFlagWaitIterations = 1'000;

spi::Registers &gyro_bus() { return spi::regs(board::kGyroSpi); }

void select(bool on) {
    auto &port = gpio::regs(board::kGyroCs.port);
    port.bsrr.write(on ? gpio::Bsrr::br(board::kGyroCs.pin) : gpio::Bsrr::bs(board::kGyroCs.pin));  // low selects
}

// One full-duplex frame: `out` sent, the byte received at the same time into `in`.
SpiError exchange(uint8_t out, uint8_t &in) {
    auto &bus = gyro_bus();
    if (!wait_until([&] { return bus.sr.read().any(Sr::TXE); }, kFlagWaitIterations)) return SpiError::Timeout;
    bus.dr.write(out);
    if (!wait_until([&] { return bus.sr.read().any(Sr::RXNE); }, kFlagWaitIterations)) return SpiError::Timeout;
    in = bus.dr.read();
    return SpiError::None;
}

// Ends a transaction: the last frame off the wire (BSY low, §28.5.10), then CS high.
SpiError end(SpiError result) {
    auto &bus = gyro_bus();
    if (!wait_until([&] { return !bus.sr.read().any(Sr::BSY); }, kFlagWaitIterations) && result == SpiError::None)
        result = SpiError::Timeout;
    select(false);
    return result;
}

// A frame left in the RXFIFO by a transaction that timed out would be read as the next one's.
void drain_rx() {
    auto &bus = gyro_bus();
    wait_until(
        [&] {
            if (!bus.sr.read().any(Sr::RXNE)) return true;
            (void)bus.dr.read();
            return false;
        },
        kFlagWaitIterations);
}

}  // namespace

void init() {
    auto &bus = gyro_bus();
    bus.cr1.write(reg::Bits<Cr1>());  // SPE = 0 while configuring (§28.5.7)
    // Mode 3 (CPOL = CPHA = 1, L3GD20 datasheet: SPC idles high, data latched on the rising
    // edge), MSB first, master; NSS by software, held high so the master never sees a mode fault.
    const reg::Bits<Cr1> config =
        Cr1::BR::of(kBaudRate) | Cr1::CPOL | Cr1::CPHA | Cr1::MSTR | Cr1::SSM | Cr1::SSI;
    bus.cr1.write(config);
    bus.cr2.write(Cr2::DS::of(Cr2::kDs8Bit) | Cr2::FRXTH);  // RXNE as soon as one byte is in
    bus.cr1.write(config | Cr1::SPE);
}

SpiError read(uint8_t command, uint8_t *out, unsigned n) {
    drain_rx();
    select(true);
    uint8_t ignored = 0;
    SpiError result = exchange(command, ignored);
    for (unsigned i = 0; i < n && result == SpiError::None; ++i) result = exchange(0, out[i]);
    return end(result);
}

SpiError write(uint8_t command, uint8_t value) {
    drain_rx();
    select(true);
    uint8_t ignored = 0;
    SpiError result = exchange(command, ignored);
    if (result == SpiError::None) result = exchange(value, ignored);
    return end(result);
}

}  // namespace spi_master
