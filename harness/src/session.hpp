// SPDX-License-Identifier: MIT
// The bench inside the emulator: the STM32F072 models, the sensor chips on the
// board's buses, the rig at the pins, the link partner on the board's USART and the recorder, all
// in lockstep with QEMU's virtual clock.
#pragma once
#include <cstdio>
#include <array>
#include <deque>
#include <map>
#include <memory>
#include <pthread.h>
#include <string>

#include "../../firmware/link/link_protocol.hpp"
#include "hil/bridge_abi.h"
#include "hil/findings.hpp"
#include "hil/hinge_rig.hpp"
#include "hil/l3gd20.hpp"
#include "hil/lsm303dlhc.hpp"
#include "hil/run_config.hpp"
#include "hil/stm32f072.hpp"
#include "capped_file.hpp"

namespace hil {

// Watches one I2C target's traffic the way a bus analyser would, and inserts the bus
// faults of that device. Each segment (START .. repeated START or STOP) is logged as one
// `i2c_seg` event with every byte and its end time, for the wire-level VCD (hil export).
class I2cProbe : public I2cTarget {
public:
    // The fault of a type active on this device at t, or nullptr.
    using FaultAt = std::function<const FaultSpec *(const char *type, Time t)>;
    // lines_routed: whether the bus's SCL and SDA pins are routed to the I2C block (a device
    // on pins the block does not drive sees no traffic, and acknowledges nothing).
    I2cProbe(uint8_t address7, I2cTarget &inner, std::function<void(Time, uint8_t reg)> on_data_read, FaultAt fault,
             std::function<Time()> scl_ns, std::function<bool()> lines_routed, EventSink &sink)
        : address7_(address7), inner_(inner), on_data_read_(std::move(on_data_read)), fault_(std::move(fault)),
          scl_ns_(std::move(scl_ns)), lines_routed_(std::move(lines_routed)), sink_(sink) {}
    bool start(Time t, bool read) override {
        flush(t, false);
        // Off the bus (a fault) or on pins not routed to the block: its address is not acknowledged.
        const bool ack = !fault_("device_absent", t) && lines_routed_() && inner_.start(t, read);
        seg_ = {true, t, read, ack, {}};
        if (!ack) return false;
        if (!read) sub_pending_ = true;
        first_read_ = read;
        return true;
    }
    bool write(Time t, uint8_t b) override {
        const bool ack = !fault_("i2c_data_nack", t) && inner_.write(t, b);  // a NACKed byte is not taken
        if (ack && sub_pending_) { sub_ = b; sub_pending_ = false; }
        seg_.bytes.push_back({b, ack, t});
        return ack;
    }
    uint8_t read(Time t) override {
        if (first_read_) { on_data_read_(t, sub_); first_read_ = false; }
        uint8_t b = inner_.read(t);
        if (fault_("i2c_corrupt", t)) b = static_cast<uint8_t>(b ^ 0x01u);  // one bit flipped on the wire
        seg_.bytes.push_back({b, true, t});
        return b;
    }
    void stop(Time t) override {
        inner_.stop(t);
        flush(t, true);
    }
    // A device holding SCL low releases it when the fault ends.
    Time hold_scl_until(Time t) override {
        const FaultSpec *f = fault_("clock_stretch", t);
        return f ? static_cast<Time>(std::llround(f->end_s * 1e9)) : t;
    }

private:
    struct Byte { uint8_t value; bool ack; Time end; };
    struct Segment { bool open; Time address_end; bool read, ack; std::vector<Byte> bytes; };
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
    FaultAt fault_;
    std::function<Time()> scl_ns_;
    std::function<bool()> lines_routed_;
    EventSink &sink_;
    Segment seg_{false, 0, false, false, {}};
    uint8_t sub_ = 0;
    bool sub_pending_ = false, first_read_ = false;
};

// The same for a device on SPI: the device_absent fault (the chip ignores its select, MISO
// undriven) and the data read that starts a control period (the first data byte of a
// read of on_data_read's register).
class SpiProbe : public SpiTarget {
public:
    using Absent = std::function<bool(Time)>;
    SpiProbe(SpiTarget &inner, std::function<void(Time, uint8_t reg)> on_data_read, Absent absent)
        : inner_(inner), on_data_read_(std::move(on_data_read)), absent_(std::move(absent)) {}
    void select(Time t) override {
        frames_ = 0;
        inner_.select(t);
    }
    void deselect(Time t) override { inner_.deselect(t); }
    uint32_t exchange(Time t, uint32_t mosi, unsigned bits, unsigned mode) override {
        if (absent_(t)) return ~0u;  // not selected in effect: nothing read, MISO undriven
        // The command byte (first on the wire) and, in a 16-bit frame, the first data byte with it.
        if (frames_++ == 0) {
            command_ = static_cast<uint8_t>(bits > 8 ? mosi >> (bits - 8) : mosi);
            if (bits > 8) on_data_read_(t, command_);
        } else if (frames_ == 2 && bits <= 8) {
            on_data_read_(t, command_);
        }
        return inner_.exchange(t, mosi, bits, mode);
    }

private:
    SpiTarget &inner_;
    std::function<void(Time, uint8_t)> on_data_read_;
    Absent absent_;
    unsigned frames_ = 0;
    uint8_t command_ = 0;
};

class Session : public EventSink {
public:
    Session(const hil_host &host, const std::string &config_path);
    ~Session() override;
    int read(uint32_t addr, unsigned size, Time now, uint32_t &value);
    int write(uint32_t addr, unsigned size, uint32_t value, Time now);
    void on_timer(Time now);
    void on_reset(Time now);

    void event(Time t, const char *kind, const std::string &text) override;
    void guest_error(Time t, uint32_t addr, const std::string &what) override;
    void unmodelled(Time t, uint32_t addr, const std::string &what, GapScope scope) override;
    const RunConfig &config() const { return cfg_; }
    bool recording() const override { return static_cast<bool>(events_); }

private:
    // A chip on the board outside the MCU (the sensors): its reports name it as their
    // block, with the chip's own register number.
    class DeviceSink : public EventSink {
    public:
        DeviceSink(Session &s, const char *name) : s_(s), name_(name) {}
        void event(Time t, const char *kind, const std::string &text) override { s_.event(t, kind, text); }
        void guest_error(Time t, uint32_t reg, const std::string &what) override {
            s_.report(Finding::guest_error, t, reg, what, GapScope::access, name_);
        }
        void unmodelled(Time t, uint32_t reg, const std::string &what, GapScope scope) override {
            s_.report(Finding::unmodelled, t, reg, what, scope, name_);
        }
        bool recording() const override { return s_.recording(); }

    private:
        Session &s_;
        const char *name_;
    };
    // Counts a report per (kind, block, register, PC) and logs the first few of each whole;
    // device names the block for a chip outside the MCU (addr is then its register).
    void report(Finding kind, Time t, uint32_t addr, const std::string &what, GapScope scope, const char *device = nullptr);
    bool from_debugger();
    std::string findings_json() const;
    void write_headers();
    void after_activity();
    void advance_plant(Time t);
    SensorTruth truth_at(Time t);
    const FaultSpec *active_fault(const char *type, const std::string &target, Time t) const;
    bool fault_active(const char *type, const std::string &target, Time t) const;
    SensorTruth sensor_input(const char *sensor, Time t);
    void apply_esc_inputs();
    void wire_sensors();
    void wire_escs();
    void wire_link();
    I2cBus &i2c_bus(const std::string &bus);
    Stm32f0I2c &i2c_block(const std::string &bus);
    bool routed(const BoardPin &p) const;
    void deliver_link_byte(Time t);
    void on_uart_tx(Time t, uint8_t byte);
    void finish(Time now, const char *why);
    void fault_begins(Time t, const FaultSpec &f);
    bool bus_error_injected(uint32_t addr, Time now);
    void drive_irq(unsigned line, Time t);
    std::string firmware_json() const;

    hil_host host_;
    RunConfig cfg_;
    Scheduler sched_;
    I2cBus i2c1_bus_;
    std::unique_ptr<Stm32f072> chip_;
    DeviceSink gyro_sink_{*this, "L3GD20"}, accel_sink_{*this, "LSM303DLHC-A"}, mag_sink_{*this, "LSM303DLHC-M"};
    std::unique_ptr<Plant> rig_;
    std::unique_ptr<L3gd20> gyro_;
    std::unique_ptr<Lsm303Accel> accel_;
    std::unique_ptr<Lsm303Mag> mag_;
    std::vector<std::unique_ptr<I2cProbe>> i2c_probes_;
    std::unique_ptr<SpiProbe> spi_probe_;
    // The ESC inputs (the board's escs) and the blocks of the board's link and console.
    struct Esc {
        const EscWiring *wiring;
        Stm32f0Tim *timer;
    };
    std::vector<Esc> escs_;
    Stm32f0Usart *link_usart_ = nullptr, *console_usart_ = nullptr;

    // Plant in lockstep: fixed steps, a short history for sensors sampling the recent past.
    Time step_ns_ = 1'000'000;
    Time plant_t_ = 0;
    std::deque<RigState> history_;

    // Link partner: bytes queued for the firmware's RX pin.
    std::deque<std::pair<Time, uint8_t>> rx_queue_;
    Scheduler::Id rx_event_ = 0, end_event_ = 0, irq_refresh_event_ = 0;
    hlink::Parser tx_parser_;
    Time last_tx_byte_ns_ = 0;
    hlink::Telemetry telemetry_{};
    uint32_t telemetry_frames_ = 0, boot_frames_ = 0;
    // The firmware's own reports over the link.
    struct FirmwareFacts {
        hlink::Boot boot{};
        uint32_t fault_reports = 0;
        uint32_t max_work_us = 0;
        uint32_t min_stack_free = UINT32_MAX;
        std::vector<uint8_t> save_results;
        std::map<std::string, float> params;
    } fw_;
    Time access_t_ = 0;  // virtual time of the bridge call being served (access, timer, reset)
    std::array<bool, HIL_BRIDGE_NUM_IRQS> irq_level_{};  // what the chip models drive
    std::array<bool, HIL_BRIDGE_NUM_IRQS> irq_seen_{};   // what the NVIC was last given

    RecordBudget budget_{0};
    CappedFile trace_, events_, uart_;
    CappedFile console_;  // console.txt: the console USART's bytes as text, written as they are sent
    uint64_t accesses_ = 0, resets_ = 0, timer_calls_ = 0, watchdog_resets_ = 0;
    // The bench's gaps and the firmware's mistakes, counted per key (status.json "findings").
    FindingCounter findings_;
    uint64_t findings_logged_ = 0;  // of them, the ones logged whole (the first few on stderr too)
    // The bus access being served, so a report about its address can say what it was.
    struct Access {
        bool active = false, write = false;
        uint32_t addr = 0, value = 0;
        unsigned size = 0;
    } access_;
    // Accesses an attached debugger made (the gdbstub, the monitor): neither counted nor
    // reported, and its reads do not change the models (Stm32f072::peek).
    uint64_t debugger_accesses_ = 0;
    bool debugger_access_ = false;
    bool vcpu_known_ = false;
    pthread_t vcpu_thread_{};
    uint64_t writes_ = 0;      // of accesses_ (bus_accesses), the writes
    uint64_t irq_raises_ = 0;  // peripheral IRQ lines gone high (each one wakes or preempts the core if enabled)
    bool powered_ = false, finished_ = false;
    // Why the next QEMU reset happens: SYSRESETREQ (software) unless a model asked for it.
    Stm32f0Rcc::ResetCause pending_reset_ = Stm32f0Rcc::ResetCause::Software;
};

}  // namespace hil
