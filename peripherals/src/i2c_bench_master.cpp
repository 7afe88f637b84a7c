// SPDX-License-Identifier: MIT
// The bench as an I2C bus master (i2c_bench_master.hpp). Timing: SCL at bus_hz, one SCL
// period for the START (or repeated START), each bit (8 data bits and the ACK) and the STOP;
// the slave's steps are called when their clocks have run. A stretch (the slave holding SCL
// low) holds back the next clock; the time spent in stretches is in the transaction's event.
#include "hil/i2c_bench_master.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hil {

namespace {
constexpr unsigned kDataBits = 8;
constexpr uint8_t kHeader10 = 0xF0;  // 11110xx0: a 10-bit address's first byte (UM10204 3.1.11)
}  // namespace

I2cBenchMaster::I2cBenchMaster(std::string bus, Scheduler &sched, EventSink &log, I2cSlavePort &slave,
                               std::function<bool()> lines_ok)
    : bus_(std::move(bus)), sched_(sched), log_(log), slave_(slave), lines_ok_(std::move(lines_ok)) {
    id_ = sched_.add([this](Time t) { run(t); });
    slave_.released = [this](Time t) { on_released(t); };
}

Time I2cBenchMaster::period() const { return static_cast<Time>(std::llround(1e9 / cur_.bus_hz)); }

void I2cBenchMaster::submit(const I2cMasterTransfer &t) {
    queue_.push_back(t);
    if (step_ == Step::idle && queue_.size() == 1) go(Step::start, t.at);
}

void I2cBenchMaster::stop() {
    queue_.clear();
    step_ = Step::idle;
    waiting_ = false;
    sched_.cancel(id_);
}

void I2cBenchMaster::go(Step s, Time at) {
    step_ = s;
    sched_.at(id_, at);
}

std::string I2cBenchMaster::head() const {
    char b[48];
    std::snprintf(b, sizeof b, "%s 0x%0*X ", bus_.c_str(), cur_.ten_bit ? 3 : 2, cur_.address);
    return b;
}

std::string I2cBenchMaster::bytes_text(const std::vector<uint8_t> &bytes) const {
    std::string s;
    for (uint8_t x : bytes) {
        char h[4];
        std::snprintf(h, sizeof h, "%02X", x);
        s += (s.empty() ? "" : " ") + std::string(h);
    }
    return s;
}

// START (26.4.8's "master" side): the address bytes with W (10-bit: the header and the low
// byte), or a 7-bit address with R when nothing is written.
void I2cBenchMaster::begin(Time t) {
    cur_ = queue_.front();
    queue_.pop_front();
    written_.clear();
    read_.clear();
    stretched_ = 0;
    index_ = 0;
    address_index_ = 0;
    if (lines_ok_ && !lines_ok_()) return finish(t, "not made: SCL/SDA are not routed to the bus's I2C pins");
    if (slave_.master_active(t)) return finish(t, "not made: the bus is busy (the chip's I2C is a master on it)");
    reading_ = !cur_.ten_bit && cur_.write.empty() && cur_.read > 0;
    if (cur_.ten_bit)
        address_bytes_ = {static_cast<uint8_t>(kHeader10 | ((cur_.address >> 8) & 3u) << 1), static_cast<uint8_t>(cur_.address & 0xFFu)};
    else
        address_bytes_ = {static_cast<uint8_t>((cur_.address & 0x7Fu) << 1 | (reading_ ? 1u : 0u))};
    slave_.bus_start(t);
    go(Step::address, t + period() * (1 + kDataBits));
}

void I2cBenchMaster::run(Time t) {
    if (waiting_) {  // the stretch timeout: the slave still holds SCL
        waiting_ = false;
        stretched_ += t - wait_from_;
        char b[128];
        const bool rd = reading_;
        std::snprintf(b, sizeof b, "timeout: the slave held SCL low %.3f ms before %s byte %zu", (t - wait_from_) / 1e6,
                      rd ? "read" : "write", index_ + 1);
        std::string what = b;
        if (!written_.empty()) what += "; wrote " + bytes_text(written_);
        if (!read_.empty()) what += "; read " + bytes_text(read_);
        const std::deque<I2cMasterTransfer> rest = queue_;
        queue_.clear();
        finish(t, what);
        queue_ = rest;
        step_ = Step::abandoned;  // its STOP when SCL is let go; what is queued waits for it
        return;
    }
    const Time T = period();
    switch (step_) {
    case Step::idle:
    case Step::abandoned:
        return;
    case Step::start:
        return begin(t);
    case Step::address:
        ack_ = slave_.bus_address(t, address_bytes_[address_index_]);
        return go(Step::address_ack, t + T);
    case Step::address_ack:
        if (!ack_) {
            step_ = Step::stop;
            slave_.bus_stop(t + T);
            return finish(t + T, std::string("NACK on the address") + (reading_ && cur_.ten_bit ? " (the read header)" : "") +
                                     (written_.empty() ? "" : "; wrote " + bytes_text(written_)));
        }
        if (++address_index_ < address_bytes_.size()) return go(Step::address, t + T * kDataBits);
        index_ = 0;
        return data_step(t);
    case Step::data_gate:
        return data_step(t);
    case Step::write_bits:
        slave_.bus_write(t, cur_.write[index_]);
        step_ = Step::write_gate;
        [[fallthrough]];
    case Step::write_gate:
        if (slave_.scl_held(t)) {  // between the 8th and 9th pulse: RXDR full, or TCR
            waiting_ = true;
            wait_from_ = t;
            return go(Step::write_gate, t + cur_.stretch_timeout);
        }
        ack_ = slave_.bus_write_ack(t);
        return go(Step::write_ack, t + T);
    case Step::write_ack:
        if (!ack_) {
            slave_.bus_stop(t + T);
            char b[64];
            std::snprintf(b, sizeof b, "NACK on byte %zu of the write", index_ + 1);
            return finish(t + T, std::string(b) + (written_.empty() ? "" : "; wrote " + bytes_text(written_)));
        }
        written_.push_back(cur_.write[index_++]);
        return data_step(t);
    case Step::read_bits: {
        const bool last = read_.size() >= cur_.read;  // this byte is in read_ already
        slave_.bus_read_ack(t, !last);  // the master ACKs every byte but the last (UM10204 3.1.6)
        ++index_;
        return go(Step::data_gate, t + T);
    }
    case Step::restart:
        slave_.bus_start(t);
        reading_ = true;
        index_ = 0;
        address_index_ = 0;
        address_bytes_ = {cur_.ten_bit ? static_cast<uint8_t>(kHeader10 | ((cur_.address >> 8) & 3u) << 1 | 1u)
                                       : static_cast<uint8_t>((cur_.address & 0x7Fu) << 1 | 1u)};
        return go(Step::address, t + T * (1 + kDataBits));
    case Step::stop:
        slave_.bus_stop(t + T);
        {
            std::string what;
            if (!written_.empty()) what += "wrote " + bytes_text(written_);
            if (!read_.empty()) what += std::string(what.empty() ? "" : " ") + "read " + bytes_text(read_);
            if (what.empty()) what = "ACK";
            if (stretched_) {
                char b[48];
                std::snprintf(b, sizeof b, " (SCL stretched %.3f us)", stretched_ / 1e3);
                what += b;
            }
            return finish(t + T, what);
        }
    }
}

// Before each byte, a repeated START or the STOP: the slave may hold SCL (ADDR, an empty TXDR).
void I2cBenchMaster::data_step(Time t) {
    step_ = Step::data_gate;
    if (slave_.scl_held(t)) {
        waiting_ = true;
        wait_from_ = t;
        return go(Step::data_gate, t + cur_.stretch_timeout);
    }
    const Time T = period();
    if (reading_) {
        if (index_ < cur_.read) {
            read_.push_back(slave_.bus_read(t));
            return go(Step::read_bits, t + T * kDataBits);
        }
        step_ = Step::stop;
        return run(t);
    }
    if (index_ < cur_.write.size()) return go(Step::write_bits, t + T * kDataBits);
    if (cur_.read > 0) return go(Step::restart, t + T);
    step_ = Step::stop;
    run(t);
}

// The slave let SCL go: the held-back step runs now (from the scheduler, after the access
// that released it); a transaction given up on gets its STOP.
void I2cBenchMaster::on_released(Time t) {
    if (step_ == Step::abandoned) {
        slave_.bus_stop(t + period());
        log_.event(t + period(), "i2c_master", head() + "STOP after the timeout, once the slave let SCL go");
        step_ = Step::idle;
        if (!queue_.empty()) go(Step::start, std::max(queue_.front().at, t + period()));
        return;
    }
    if (!waiting_) return;
    waiting_ = false;
    stretched_ += t - wait_from_;
    sched_.at(id_, t);
}

void I2cBenchMaster::finish(Time t, const std::string &outcome) {
    result_ = outcome;
    log_.event(t, "i2c_master", head() + outcome);
    step_ = Step::idle;
    if (!queue_.empty()) go(Step::start, std::max(queue_.front().at, t));
}

}  // namespace hil
