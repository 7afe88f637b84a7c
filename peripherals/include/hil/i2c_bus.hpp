// SPDX-License-Identifier: MIT
// An I2C bus as the controller sees it: targets answer START/address, bytes and STOP.
#pragma once
#include <cstdint>
#include <algorithm>
#include <functional>
#include <map>

#include "hil/periph.hpp"

namespace hil {

class I2cTarget {
public:
    virtual ~I2cTarget() = default;
    // Address phase; `read` is the R/W bit. Returns ACK.
    virtual bool start(Time t, bool read) = 0;
    // Controller writes a byte; returns ACK.
    virtual bool write(Time t, uint8_t byte) = 0;
    // Controller reads a byte (it ACKs all but the last; the target need not care).
    virtual uint8_t read(Time t) = 0;
    virtual void stop(Time t) = 0;
    // Clock stretching (UM10204 3.1.9): the target holds SCL low before the next data
    // byte until the returned time (t: it does not stretch).
    virtual Time hold_scl_until(Time t) { return t; }
};

// A controller in slave mode (the STM32's I2C addressed by a master on its bus, RM0091 26.4.8),
// as that master sees it: each call is one step of the master's frame, made when the step's
// clocks have run (t: the end of the step's last SCL pulse). At the points where a slave may
// stretch the clock (before a byte, and between a received byte's 8th and 9th pulse) the
// master asks scl_held(); while it is true the master waits, and the slave calls `released`
// when it lets SCL go (UM10204 3.1.9).
class I2cSlavePort {
public:
    virtual ~I2cSlavePort() = default;
    // START or repeated START on the bus.
    virtual void bus_start(Time t) = 0;
    // An address byte clocked in (7-bit address and R/W, a 10-bit header, or a 10-bit address's
    // low byte after its header): whether the slave ACKs it.
    virtual bool bus_address(Time t, uint8_t byte) = 0;
    // A data byte from the master clocked in (8 pulses); its ACK follows at bus_write_ack.
    virtual void bus_write(Time t, uint8_t byte) = 0;
    virtual bool bus_write_ack(Time t) = 0;
    // The slave's next byte, whose first bit goes on SDA now; the master's ACK or NACK of it.
    virtual uint8_t bus_read(Time t) = 0;
    virtual void bus_read_ack(Time t, bool ack) = 0;
    virtual void bus_stop(Time t) = 0;
    virtual bool scl_held(Time t) = 0;
    // The controller uses the bus as a master itself (its START came first).
    virtual bool master_active(Time t) = 0;
    std::function<void(Time)> released;
};

class I2cBus {
public:
    void attach(uint8_t address7, I2cTarget *target) { targets_[address7] = target; }
    void attach10(uint16_t address10, I2cTarget *target) { targets10_[address10] = target; }
    // Something holds SDA low (a stuck target), or another master holds the bus: no START
    // can be made until the returned time (t: the line is free). The controller stays BUSY
    // meanwhile.
    std::function<Time(Time)> sda_low_until;
    Time sda_free_at(Time t) const { return sda_low_until ? std::max(t, sda_low_until(t)) : t; }
    // Another master holding the bus (its transfers chained by repeated STARTs, no STOP): the
    // last START it made at or before t, kNever while it holds no bus. A controller enabled
    // before that START has detected it: BUSY (RM0091 26.7.7).
    std::function<Time(Time)> foreign_start;
    Time foreign_start_at(Time t) const { return foreign_start ? foreign_start(t) : kNever; }
    // Fault insertion: a disturbance on the lines while the address or a byte moved in
    // [from, to): another driver pulling SDA low while the controller sends a 1 (arbitration
    // lost), or an SDA edge while SCL is high, a START or STOP out of place (bus error).
    enum class LineFault { none, arbitration_lost, bus_error };
    std::function<LineFault(Time from, Time to)> disturbance;
    LineFault disturbed(Time from, Time to) const { return disturbance ? disturbance(from, to) : LineFault::none; }
    // Returns the target that ACKs `address7`, or nullptr (NACK).
    I2cTarget *find(uint8_t address7) const {
        auto it = targets_.find(address7);
        return it == targets_.end() ? nullptr : it->second;
    }
    // The same for a 10-bit address (UM10204 3.1.11); nullptr: the header byte is NACKed.
    I2cTarget *find10(uint16_t address10) const {
        auto it = targets10_.find(address10);
        return it == targets10_.end() ? nullptr : it->second;
    }

private:
    std::map<uint8_t, I2cTarget *> targets_;
    std::map<uint16_t, I2cTarget *> targets10_;
};

}  // namespace hil
