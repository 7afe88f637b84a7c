// SPDX-License-Identifier: MIT
// STM32F0 serial peripheral interface (SPI1/SPI2) in master mode, RM0091 section 28.
#pragma once
#include <deque>

#include "hil/periph.hpp"

namespace hil {

namespace spi {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, SR = 0x08, DR = 0x0C, CRCPR = 0x10, RXCRCR = 0x14, TXCRCR = 0x18, I2SCFGR = 0x1C, I2SPR = 0x20,
};
// SPI_CR1 (28.9.1), all rw, reset 0
constexpr Field CPHA{0}, CPOL{1}, MSTR{2}, BR{3, 3}, SPE{6}, LSBFIRST{7}, SSI{8}, SSM{9}, RXONLY{10}, CRCL{11},
    CRCNEXT{12}, CRCEN{13}, BIDIOE{14}, BIDIMODE{15};
constexpr Field kCr1Fields[] = {CPHA, CPOL, MSTR, BR, SPE, LSBFIRST, SSI, SSM, RXONLY, CRCL, CRCNEXT, CRCEN, BIDIOE, BIDIMODE};
// SPI_CR2 (28.9.2), all rw, reset 0x0700: DS = 0111 (8 bits)
constexpr Field RXDMAEN{0}, TXDMAEN{1}, SSOE{2}, NSSP{3}, FRF{4}, ERRIE{5}, RXNEIE{6}, TXEIE{7}, DS{8, 4, Access::rw, 7},
    FRXTH{12}, LDMA_RX{13}, LDMA_TX{14};
constexpr Field kCr2Fields[] = {RXDMAEN, TXDMAEN, SSOE, NSSP, FRF, ERRIE, RXNEIE, TXEIE, DS, FRXTH, LDMA_RX, LDMA_TX};
// SPI_SR (28.9.3), reset 0x0002 (TXE): CRCERR rc_w0, the rest r
constexpr Field RXNE{0, 1, Access::r}, TXE{1, 1, Access::r, 1}, CHSIDE{2, 1, Access::r}, UDR{3, 1, Access::r},
    CRCERR{4, 1, Access::rc_w0}, MODF{5, 1, Access::r}, OVR{6, 1, Access::r}, BSY{7, 1, Access::r}, FRE{8, 1, Access::r},
    FRLVL{9, 2, Access::r}, FTLVL{11, 2, Access::r};
constexpr Field kSrFields[] = {RXNE, TXE, CHSIDE, UDR, CRCERR, MODF, OVR, BSY, FRE, FRLVL, FTLVL};
constexpr Field kDrFields[] = {{0, 16}};                            // SPI_DR (28.9.4): DR[15:0] rw
constexpr Field kCrcprFields[] = {{0, 16, Access::rw, 0x0007}};     // SPI_CRCPR (28.9.5): CRCPOLY[15:0] rw
constexpr Field kCrcrFields[] = {{0, 16, Access::r}};               // SPI_RXCRCR, SPI_TXCRCR (28.9.6-7): r
// SPI_I2SCFGR (28.9.8), all rw, reset 0
constexpr Field CHLEN{0}, DATLEN{1, 2}, CKPOL{3}, I2SSTD{4, 2}, PCMSYNC{7}, I2SCFG{8, 2}, I2SE{10}, I2SMOD{11};
constexpr Field kI2scfgrFields[] = {CHLEN, DATLEN, CKPOL, I2SSTD, PCMSYNC, I2SCFG, I2SE, I2SMOD};
// SPI_I2SPR (28.9.9), all rw, reset 0x0002: I2SDIV = 2
constexpr Field I2SDIV{0, 8, Access::rw, 2}, ODD{8}, MCKOE{9}, kI2sprFields[] = {I2SDIV, ODD, MCKOE};
constexpr Reg kCr1 = reg("SPIx_CR1", CR1, kCr1Fields), kCr2 = reg("SPIx_CR2", CR2, kCr2Fields),
              kSr = reg("SPIx_SR", SR, kSrFields), kDr = reg("SPIx_DR", DR, kDrFields),
              kCrcpr = reg("SPIx_CRCPR", CRCPR, kCrcprFields), kRxcrcr = reg("SPIx_RXCRCR", RXCRCR, kCrcrFields),
              kTxcrcr = reg("SPIx_TXCRCR", TXCRCR, kCrcrFields), kI2scfgr = reg("SPIx_I2SCFGR", I2SCFGR, kI2scfgrFields),
              kI2spr = reg("SPIx_I2SPR", I2SPR, kI2sprFields);
constexpr unsigned kFifoBytes = 4;  // RXFIFO and TXFIFO are 32 bits each (28.5.9)
}  // namespace spi

class Stm32f0Spi : public TimedBlock {
public:
    // pclk_hz: the APB clock both SPIs run from (RM0091 6.2); the bit rate is PCLK / 2^(BR+1).
    Stm32f0Spi(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> pclk_hz);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;
    void reset(Time now) override;
    double sck_hz() const;
    // Time a data frame of DS bits takes on the wire (no gap between frames in master mode).
    Time frame_time() const;
    // DMA requests (28.5.10): TX while TXE with TXDMAEN, RX while RXNE with RXDMAEN.
    bool dma_tx_request() const;
    bool dma_rx_request() const;
    // The wire, wired by the chip to what sits on the bus (SpiTarget::exchange's terms); unset:
    // nothing is attached and MISO reads 0.
    std::function<uint32_t(Time, uint32_t mosi, unsigned bits, unsigned mode)> exchange;
    // The NSS pin's input level is low (hardware NSS, SSM = 0): a master sees a mode fault.
    std::function<bool()> nss_input_low;

private:
    unsigned data_bits() const;
    unsigned frame_bytes() const { return data_bits() > 8 ? 2 : 1; }
    bool rxne() const;
    bool txe() const { return txf_.size() <= spi::kFifoBytes / 2; }
    uint32_t status() const;
    bool master_running() const;
    void advance(Time now);
    void start_next(Time t);
    void finish_frame(Time t);
    void check_mode_fault(Time now);
    void push_tx(uint32_t frame, unsigned bytes, Time now);
    uint32_t pop_rx(unsigned bytes);
    void on_event(Time t) override;
    void update();
    void report_once(bool &done, Time now, uint32_t offset, const char *what);

    uint32_t cr1_ = spi::kCr1.reset(), cr2_ = spi::kCr2.reset(), crcpr_ = spi::kCrcpr.reset();
    uint32_t rxcrc_ = spi::kRxcrcr.reset(), txcrc_ = spi::kTxcrcr.reset();
    uint32_t i2scfgr_ = spi::kI2scfgr.reset(), i2spr_ = spi::kI2spr.reset();
    bool ovr_ = false, modf_ = false, crcerr_ = false;
    bool ovr_dr_read_ = false;   // OVR clears on a DR read followed by an SR read (28.5.10)
    bool modf_sr_seen_ = false;  // MODF clears on an SR access followed by a CR1 write
    std::deque<uint8_t> txf_, rxf_;
    bool shifting_ = false, shifting_crc_ = false, crc_sent_ = false;
    uint32_t shift_ = 0;
    unsigned shift_bits_ = 0;
    Time shift_end_ = kNever;
    bool slave_reported_ = false, i2s_reported_ = false, ti_reported_ = false, nss_reported_ = false, ldma_reported_ = false;
};

}  // namespace hil
