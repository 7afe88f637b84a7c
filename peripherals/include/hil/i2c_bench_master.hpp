// SPDX-License-Identifier: MIT
// The bench as an I2C bus master (UM10204 3.1): towards a controller in slave mode on the bus
// (I2cSlavePort, the STM32's I2C addressed as a slave, RM0091 26.4.8) it makes START, the
// address with R/W (7-bit, or 10-bit as UM10204 3.1.11 draws it), writes bytes, reads N bytes
// (ACKing all but the last), and STOP, with SCL from the bus frequency. Where the slave holds
// SCL low the master waits, at most the stretch timeout; past it the transaction ends as a
// timeout (a master that gave up sends its STOP once the slave lets SCL go). Each transaction
// ends in one `i2c_master` event naming what moved.
#pragma once
#include <deque>
#include <string>
#include <vector>

#include "hil/i2c_bus.hpp"
#include "hil/periph.hpp"

namespace hil {

struct I2cMasterTransfer {
    uint16_t address = 0;
    bool ten_bit = false;
    std::vector<uint8_t> write;  // sent first (after the address with W)
    unsigned read = 0;           // then read (a repeated START with R if something was written)
    double bus_hz = 100e3;
    Time stretch_timeout = 25'000'000;  // 25 ms, the SMBus clock-low timeout (tTIMEOUT)
    Time at = 0;
};

class I2cBenchMaster {
public:
    // bus: the name in events ("I2C1"); lines_ok: whether SCL and SDA reach the slave (its
    // pins routed), else the transaction is an event and nothing moves.
    I2cBenchMaster(std::string bus, Scheduler &sched, EventSink &log, I2cSlavePort &slave, std::function<bool()> lines_ok);
    I2cBenchMaster(const I2cBenchMaster &) = delete;
    I2cBenchMaster &operator=(const I2cBenchMaster &) = delete;
    // A transaction from t.at (or after the one before it ends).
    void submit(const I2cMasterTransfer &t);
    void stop();  // cancels whatever is left (the run ends)
    bool idle() const { return step_ == Step::idle && queue_.empty(); }
    // The last transaction's bytes read, for tests.
    const std::vector<uint8_t> &last_read() const { return read_; }
    const std::string &last_result() const { return result_; }

private:
    enum class Step { idle, start, address, address_ack, data_gate, write_bits, write_gate, write_ack, read_bits, restart, stop, abandoned };
    void run(Time t);
    void go(Step s, Time at);
    void begin(Time t);
    void data_step(Time t);
    void finish(Time t, const std::string &outcome);
    void on_released(Time t);
    Time period() const;
    std::string head() const;
    std::string bytes_text(const std::vector<uint8_t> &b) const;

    std::string bus_;
    Scheduler &sched_;
    EventSink &log_;
    I2cSlavePort &slave_;
    std::function<bool()> lines_ok_;
    Scheduler::Id id_;
    std::deque<I2cMasterTransfer> queue_;
    I2cMasterTransfer cur_;
    Step step_ = Step::idle;
    Step after_gate_ = Step::idle;  // the step a stretch holds back
    bool waiting_ = false;          // SCL held by the slave since wait_from_
    Time wait_from_ = 0, stretched_ = 0;
    std::vector<uint8_t> address_bytes_;
    size_t address_index_ = 0;
    bool reading_ = false;       // the address phase in progress is the read one
    bool ack_ = false;
    size_t index_ = 0;           // the data byte in flight
    std::vector<uint8_t> written_, read_;
    std::string result_;
};

}  // namespace hil
