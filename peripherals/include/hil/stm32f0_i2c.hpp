// SPDX-License-Identifier: MIT
// STM32F0 I2C v2 controller (I2C1/I2C2), RM0091 section 26: master mode with 7- and 10-bit
// addressing, NBYTES with RELOAD/TCR for transfers of more than 255 bytes, AUTOEND or TC
// (stm32f0_i2c.cpp); slave mode towards a master on the bus (stm32f0_i2c_slave.cpp): own
// addresses OAR1 (7/10-bit) and OAR2 with OA2MSK, the general call, ADDR with ADDCODE/DIR,
// clock stretching or NOSTRETCH with OVR, slave byte control (SBC, NBYTES, RELOAD).
#pragma once
#include "hil/i2c_bus.hpp"
#include "hil/periph.hpp"

namespace hil {

namespace i2c {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, OAR1 = 0x08, OAR2 = 0x0C, TIMINGR = 0x10, TIMEOUTR = 0x14,
    ISR = 0x18, ICR = 0x1C, PECR = 0x20, RXDR = 0x24, TXDR = 0x28,
};
// I2C_CR1 (26.7.1), all rw, reset 0
constexpr Field PE{0}, TXIE{1}, RXIE{2}, ADDRIE{3}, NACKIE{4}, STOPIE{5}, TCIE{6}, ERRIE{7}, DNF{8, 4},
    ANFOFF{12}, TXDMAEN{14}, RXDMAEN{15}, SBC{16}, NOSTRETCH{17}, WUPEN{18}, GCEN{19}, SMBHEN{20}, SMBDEN{21},
    ALERTEN{22}, PECEN{23};
constexpr Field kCr1Fields[] = {PE, TXIE, RXIE, ADDRIE, NACKIE, STOPIE, TCIE, ERRIE, DNF, ANFOFF,
                                TXDMAEN, RXDMAEN, SBC, NOSTRETCH, WUPEN, GCEN, SMBHEN, SMBDEN, ALERTEN, PECEN};
// I2C_CR2 (26.7.2), reset 0: START, STOP, NACK, PECBYTE rs (hardware clears them)
constexpr Field SADD{0, 10}, RD_WRN{10}, ADD10{11}, HEAD10R{12}, START{13, 1, Access::rs}, STOP{14, 1, Access::rs},
    NACK{15, 1, Access::rs}, NBYTES{16, 8}, RELOAD{24}, AUTOEND{25}, PECBYTE{26, 1, Access::rs};
constexpr Field kCr2Fields[] = {SADD, RD_WRN, ADD10, HEAD10R, START, STOP, NACK, NBYTES, RELOAD, AUTOEND, PECBYTE};
// I2C_OAR1 (26.7.3), I2C_OAR2 (26.7.4), all rw, reset 0; OA1_7 is OA1[7:1], a 7-bit OA1
constexpr Field OA1{0, 10}, OA1MODE{10}, OA1EN{15}, kOar1Fields[] = {OA1, OA1MODE, OA1EN}, OA1_7{1, 7};
constexpr Field OA2{1, 7}, OA2MSK{8, 3}, OA2EN{15}, kOar2Fields[] = {OA2, OA2MSK, OA2EN};
// I2C_TIMINGR (26.7.5), all rw, reset 0
constexpr Field SCLL{0, 8}, SCLH{8, 8}, SDADEL{16, 4}, SCLDEL{20, 4}, PRESC{28, 4};
constexpr Field kTimingrFields[] = {SCLL, SCLH, SDADEL, SCLDEL, PRESC};
// I2C_TIMEOUTR (26.7.6), all rw, reset 0
constexpr Field TIMEOUTA{0, 12}, TIDLE{12}, TIMOUTEN{15}, TIMEOUTB{16, 12}, TEXTEN{31};
constexpr Field kTimeoutrFields[] = {TIMEOUTA, TIDLE, TIMOUTEN, TIMEOUTB, TEXTEN};
// I2C_ISR (26.7.7), reset 0x01 (TXE): TXE, TXIS rs (the model acts on them), the rest r
constexpr Field TXE{0, 1, Access::rs, 1}, TXIS{1, 1, Access::rs}, RXNE{2, 1, Access::r}, ADDR{3, 1, Access::r},
    NACKF{4, 1, Access::r}, STOPF{5, 1, Access::r}, TC{6, 1, Access::r}, TCR{7, 1, Access::r}, BERR{8, 1, Access::r},
    ARLO{9, 1, Access::r}, OVR{10, 1, Access::r}, PECERR{11, 1, Access::r}, TIMEOUT{12, 1, Access::r},
    ALERT{13, 1, Access::r}, BUSY{15, 1, Access::r}, DIR{16, 1, Access::r}, ADDCODE{17, 7, Access::r};
constexpr Field kIsrFields[] = {TXE, TXIS, RXNE, ADDR, NACKF, STOPF, TC, TCR, BERR, ARLO, OVR, PECERR, TIMEOUT, ALERT,
                                BUSY, DIR, ADDCODE};
// I2C_ICR (26.7.8), all w: each clears its ISR flag
constexpr Field ADDRCF{3, 1, Access::w}, NACKCF{4, 1, Access::w}, STOPCF{5, 1, Access::w}, BERRCF{8, 1, Access::w},
    ARLOCF{9, 1, Access::w}, OVRCF{10, 1, Access::w}, PECCF{11, 1, Access::w}, TIMOUTCF{12, 1, Access::w},
    ALERTCF{13, 1, Access::w};
constexpr Field kIcrFields[] = {ADDRCF, NACKCF, STOPCF, BERRCF, ARLOCF, OVRCF, PECCF, TIMOUTCF, ALERTCF};
constexpr Field kPecrFields[] = {{0, 8, Access::r}};  // I2C_PECR (26.7.9): PEC[7:0] r
constexpr Field kRxdrFields[] = {{0, 8, Access::r}};  // I2C_RXDR (26.7.10): RXDATA[7:0] r
constexpr Field kTxdrFields[] = {{0, 8}};             // I2C_TXDR (26.7.11): TXDATA[7:0] rw
constexpr Reg kCr1 = reg("I2Cx_CR1", CR1, kCr1Fields), kCr2 = reg("I2Cx_CR2", CR2, kCr2Fields),
              kOar1 = reg("I2Cx_OAR1", OAR1, kOar1Fields), kOar2 = reg("I2Cx_OAR2", OAR2, kOar2Fields),
              kTimingr = reg("I2Cx_TIMINGR", TIMINGR, kTimingrFields),
              kTimeoutr = reg("I2Cx_TIMEOUTR", TIMEOUTR, kTimeoutrFields), kIsr = reg("I2Cx_ISR", ISR, kIsrFields),
              kIcr = reg("I2Cx_ICR", ICR, kIcrFields), kPecr = reg("I2Cx_PECR", PECR, kPecrFields),
              kRxdr = reg("I2Cx_RXDR", RXDR, kRxdrFields), kTxdr = reg("I2Cx_TXDR", TXDR, kTxdrFields);
}  // namespace i2c

class Stm32f0I2c : public TimedBlock, public I2cSlavePort {
public:
    // kernel_hz: the I2CCLK (RCC_CFGR3.I2C1SW selects HSI or SYSCLK).
    Stm32f0I2c(const char *name, EventSink &sink, Scheduler &sched, I2cBus &bus, IrqFn irq,
               std::function<uint64_t()> kernel_hz);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;  // a debugger reads RXDR (RXNE stays set, a held byte stays held)
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // One SCL period as TIMINGR and I2CCLK give it (RM0091 26.4.9).
    Time scl_period() const;
    // DMA requests (RM0091 26.4.16): TX while TXIS with TXDMAEN, RX while RXNE with RXDMAEN.
    bool dma_tx_request() const { return i2c::TXDMAEN.on(cr1_) && i2c::TXIS.on(isr_); }
    bool dma_rx_request() const { return i2c::RXDMAEN.on(cr1_) && rxne_; }
    // Bench observer: called at the start of each address phase (address, read bit).
    std::function<void(Time, uint8_t, bool)> on_address;

    // Slave mode (26.4.8), what a master on the bus drives (I2cSlavePort).
    void bus_start(Time t) override;
    bool bus_address(Time t, uint8_t byte) override;
    void bus_write(Time t, uint8_t byte) override;
    bool bus_write_ack(Time t) override;
    uint8_t bus_read(Time t) override;
    void bus_read_ack(Time t, bool ack) override;
    void bus_stop(Time t) override;
    bool scl_held(Time t) override;
    bool master_active(Time t) override;

private:
    // SclLow: a target stretches SCL past the bus timeout.
    enum class Phase { Idle, Address, WaitTx, Send, Receive, Held, WaitTc, WaitTcr, SclLow, Stopping };
    void advance(Time now);
    bool foreign_busy(Time now) const;  // another master's START seen, its STOP not yet
    void finish_phase(Time t);
    void begin_address(Time now);
    unsigned address_clocks() const;
    Time scl_low_limit() const;
    void start_byte(Phase p, Time t);
    void wait_for_software(Phase p, Time t);
    void bus_timeout(Time t);
    void line_fault(I2cBus::LineFault f, Time t);
    void continue_after_reload(Time now);
    void start_send(Time at);
    void next_tx(Time t);
    void end_of_transfer(Time t);
    void begin_stop(Time t);
    void on_event(Time t) override;
    void update_irq();
    void schedule();
    // Slave mode (stm32f0_i2c_slave.cpp)
    enum class Slave { idle, header10, receiving, transmitting };
    bool own_address7(uint8_t addr7) const;
    void addressed(Time t, bool read, uint8_t addcode);
    void slave_reset();
    void slave_request_tx(Time t);  // TXIS for the next byte, within SBC's NBYTES
    void slave_take_rx(Time t);     // the received byte into RXDR, SBC's count and TCR
    void slave_release(Time t);     // SCL let go: tell the master
    bool slave_holds() const;
    void slave_address_cleared(Time t);
    bool slave_write_cr2(uint32_t v, Time now);
    void write_oar(uint32_t offset, uint32_t v, Time now);

    I2cBus &bus_;
    uint32_t cr1_ = 0, cr2_ = 0, oar1_ = 0, oar2_ = 0, timingr_ = 0, timeoutr_ = 0;
    uint32_t isr_ = 0;  // flags only: TXE/TXIS/RXNE/BUSY are derived below
    Phase phase_ = Phase::Idle;
    Time phase_end_ = kNever;
    Time phase_start_ = 0;  // when the address or the byte in flight began to move on the lines
    I2cTarget *target_ = nullptr;
    unsigned remaining_ = 0;
    bool txdr_full_ = false;
    uint8_t txdr_ = 0, shift_ = 0, rxdr_ = 0, held_ = 0;
    bool rxne_ = false;
    // Slave state: what the master addressed, the byte received but not yet in RXDR (SCL
    // stretched before its ACK), SBC's count, whether the master is waiting on SCL.
    Slave slave_ = Slave::idle;
    bool bus_busy_ = false;          // a START seen on the bus, no STOP yet
    Time enabled_at_ = kNever;       // PE last set (kNever: PE = 0): STARTs from then on are seen
    bool slave_dir_ = false;         // ISR.DIR: 1 the master reads (slave transmitter)
    uint8_t addcode_ = 0;            // ISR.ADDCODE
    uint8_t header10_ = 0;           // the 10-bit header last ACKed (for a read's repeated START)
    bool addressed10_ = false;       // the last address match was OA1's 10-bit address (write)
    bool rx_pending_ = false;        // a received byte waits for RXDR (RXNE still set)
    uint8_t rx_shift_ = 0;
    unsigned slave_remaining_ = 0;   // SBC: bytes (RX) or TXIS events (TX) left of NBYTES
    bool master_waiting_ = false;    // the master asked scl_held() and got true
    bool slave_involved_ = false;    // addressed since the last START: STOPF at the STOP
    bool rx_overrun_ = false;        // NOSTRETCH overrun: the byte is NACKed

};

}  // namespace hil
