// SPDX-License-Identifier: MIT
// Between a sensor chip and its bus: what a bus analyser would see of the device's traffic,
// and the device's answers as its faults change them (fault_types.hpp, DeviceAnswers).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "fault_types.hpp"
#include "hil/i2c_bus.hpp"
#include "hil/spi_bus.hpp"

namespace hil {

// How the device answers at t (its faults applied).
using AnswersAt = std::function<DeviceAnswers(Time)>;

// One I2C target's traffic. Each segment (START .. repeated START or STOP) is logged as one
// `i2c_seg` event with every byte and its end time, for the wire-level VCD (hil export).
class I2cProbe : public I2cTarget {
public:
    // on_data_read: the first byte read after a write of its register number (a sample read).
    // lines_routed: whether the bus's SCL and SDA pins are routed to the I2C block (a device
    // on pins the block does not drive sees no traffic, and acknowledges nothing).
    I2cProbe(uint8_t address7, I2cTarget &inner, std::function<void(Time, uint8_t reg)> on_data_read, AnswersAt answers,
             std::function<Time()> scl_ns, std::function<bool()> lines_routed, EventSink &sink)
        : address7_(address7), inner_(inner), on_data_read_(std::move(on_data_read)), answers_(std::move(answers)),
          scl_ns_(std::move(scl_ns)), lines_routed_(std::move(lines_routed)), sink_(sink) {}
    bool start(Time t, bool read) override {
        flush(t, false);
        // Off the bus (a fault) or on pins not routed to the block: its address is not acknowledged.
        const bool ack = answers_(t).present && lines_routed_() && inner_.start(t, read);
        seg_ = {true, t, read, ack, {}};
        if (!ack) return false;
        if (!read) sub_pending_ = true;
        first_read_ = read;
        return true;
    }
    bool write(Time t, uint8_t b) override {
        const bool ack = answers_(t).takes_data && inner_.write(t, b);  // a NACKed byte is not taken
        if (ack && sub_pending_) {
            sub_ = b;
            sub_pending_ = false;
        }
        seg_.bytes.push_back({b, ack, t});
        return ack;
    }
    uint8_t read(Time t) override {
        if (first_read_) {
            on_data_read_(t, sub_);
            first_read_ = false;
        }
        uint8_t b = inner_.read(t);
        b = static_cast<uint8_t>(b ^ answers_(t).read_flips);  // flipped on the wire
        seg_.bytes.push_back({b, true, t});
        return b;
    }
    void stop(Time t) override {
        inner_.stop(t);
        flush(t, true);
    }
    Time hold_scl_until(Time t) override { return answers_(t).scl_held_until; }

private:
    struct Byte {
        uint8_t value;
        bool ack;
        Time end;
    };
    struct Segment {
        bool open;
        Time address_end;
        bool read, ack;
        std::vector<Byte> bytes;
    };
    void flush(Time t, bool stop) {
        if (!seg_.open) return;
        seg_.open = false;
        if (!sink_.recording()) return;
        std::string d = "addr " + std::to_string(address7_) + (seg_.read ? " R" : " W") + (seg_.ack ? " ack" : " nack") +
                        " scl_ns " + std::to_string(scl_ns_()) + " t0 " + std::to_string(seg_.address_end) +
                        (stop ? " stop " + std::to_string(t) : " restart") + " bytes";
        for (const Byte &b : seg_.bytes)
            d += " " + std::to_string(b.value) + (b.ack ? "+" : "-") + std::to_string(b.end - seg_.address_end);
        sink_.event(seg_.address_end, "i2c_seg", d);
    }

    uint8_t address7_;
    I2cTarget &inner_;
    std::function<void(Time, uint8_t)> on_data_read_;
    AnswersAt answers_;
    std::function<Time()> scl_ns_;
    std::function<bool()> lines_routed_;
    EventSink &sink_;
    Segment seg_{false, 0, false, false, {}};
    uint8_t sub_ = 0;
    bool sub_pending_ = false, first_read_ = false;
};

// The same for a device on SPI: absent, the chip ignores its select (MISO undriven); the
// data read that starts a control period is the first data byte of a read of a register.
class SpiProbe : public SpiTarget {
public:
    SpiProbe(SpiTarget &inner, std::function<void(Time, uint8_t command)> on_data_read, AnswersAt answers)
        : inner_(inner), on_data_read_(std::move(on_data_read)), answers_(std::move(answers)) {}
    void select(Time t) override {
        frames_ = 0;
        inner_.select(t);
    }
    void deselect(Time t) override { inner_.deselect(t); }
    uint32_t exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) override {
        if (!answers_(t).present) return kUndrivenMiso;
        // The command byte (first on the wire) and, in a 16-bit frame, the first data byte with it.
        if (frames_++ == 0) {
            command_ = static_cast<uint8_t>(bits > kCommandBits ? mosi >> (bits - kCommandBits) : mosi);
            if (bits > kCommandBits) on_data_read_(t, command_);
        } else if (frames_ == 2 && bits <= kCommandBits) {
            on_data_read_(t, command_);
        }
        return inner_.exchange(t, mosi, bits, mode);
    }

private:
    static constexpr uint32_t kUndrivenMiso = ~0u;  // the line floats high: all ones
    static constexpr unsigned kCommandBits = 8;
    SpiTarget &inner_;
    std::function<void(Time, uint8_t)> on_data_read_;
    AnswersAt answers_;
    unsigned frames_ = 0;
    uint8_t command_ = 0;
};

}  // namespace hil
