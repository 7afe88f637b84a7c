// SPDX-License-Identifier: MIT
// The in-emulator bench: routes the bridge's bus accesses to the chip models,
// runs scheduled events in virtual-time order, steps the rig when a sensor is
// sampled or an actuator changes, talks to the firmware over the board's link USART, and
// records the trace, the event log and the UART bytes into the bundle.
#include "session.hpp"

#include "capped_file.hpp"
#include "signals.hpp"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cstring>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hil {

namespace {
constexpr size_t kHistorySteps = 256;
constexpr double kSaturatingRate_rad_s = 40.0;  // 2292 dps
constexpr double kRadPerDegree = 3.14159265358979323846 / 180.0;
constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr uint32_t kSramBase = 0x20000000u, kSramBytes = 16 * 1024;
// The parameter page (firmware/src/flash_page.hpp) and the byte a flash_corrupt fault flips:
// the first stored value (param_store.hpp layout).
constexpr uint32_t kParamPageOffset = 0x1F800;
constexpr uint32_t kCorruptByte = 12;
constexpr uint64_t kGuestErrorsToStderr = 20;  // of the reports logged whole, the first few also on stderr (qemu.log)
constexpr size_t kFindingRowsInStatus = 32;    // status.json's table of the most counted keys
constexpr uint32_t kGpioBase = 0x48000000u;  // GPIOA..F (RM0091 2.2.2)
constexpr uint8_t kSpiReadBit = 0x80;         // L3GD20 SPI command byte: read (datasheet 5.2)

// What a chip mounted with these axes reads: its axis i is the board's axis |axes[i]|, reversed if negative.
void mount(double (&v)[3], const std::array<int, 3> &axes) {
    const double in[3] = {v[0], v[1], v[2]};
    for (int i = 0; i < 3; ++i) v[i] = axes[i] > 0 ? in[axes[i] - 1] : -in[-axes[i] - 1];
}
SensorTruth mounted(SensorTruth s, const std::array<int, 3> &axes) {
    if (axes == std::array<int, 3>{1, 2, 3}) return s;
    mount(s.rate_rad_s, axes);
    mount(s.specific_force_m_s2, axes);
    mount(s.field_gauss, axes);
    return s;
}

// One line of a recording, formatted with std::to_chars (printf's cost dominated recording).
class Line {
public:
    Line &num(double v, int precision, std::chars_format f = std::chars_format::general) {
        p_ = std::to_chars(p_, end(), v, f, precision).ptr;
        return *this;
    }
    Line &fixed(double v, int decimals) { return num(v, decimals, std::chars_format::fixed); }
    Line &u(uint64_t v) {
        p_ = std::to_chars(p_, end(), v).ptr;
        return *this;
    }
    Line &i(int64_t v) {
        p_ = std::to_chars(p_, end(), v).ptr;
        return *this;
    }
    Line &hex2(uint8_t v) {
        static const char digits[] = "0123456789ABCDEF";
        return ch(digits[v >> 4]).ch(digits[v & 15]);
    }
    Line &ch(char c) {
        if (p_ < end()) *p_++ = c;
        return *this;
    }
    Line &str(const char *t, size_t n) {
        n = std::min<size_t>(n, static_cast<size_t>(end() - p_));
        std::memcpy(p_, t, n);
        p_ += n;
        return *this;
    }
    void write(CappedFile &f) {
        ch('\n');
        f.write(buf_, static_cast<size_t>(p_ - buf_));
    }

private:
    char *end() { return buf_ + sizeof buf_ - 1; }  // one byte kept for the newline
    char buf_[1024];
    char *p_ = buf_;
};

}  // namespace

Session::Session(const hil_host &host, const std::string &config_path) : host_(host) {
    std::ifstream in(config_path);
    if (!in) throw std::runtime_error("cannot read run configuration " + config_path);
    std::stringstream ss;
    ss << in.rdbuf();
    cfg_ = run_config_from_json(ss.str());
    step_ns_ = static_cast<Time>(std::llround(cfg_.rig.step_s * 1e9));

    if (cfg_.record) {
        budget_.left = cfg_.max_bundle_bytes;
        trace_.open(cfg_.bundle_dir + "/trace.csv", cfg_.max_file_bytes, budget_);
        events_.open(cfg_.bundle_dir + "/events.tsv", cfg_.max_file_bytes, budget_);
        uart_.open(cfg_.bundle_dir + "/" + link_tx_file(cfg_.board), cfg_.max_file_bytes, budget_);
        console_.open(cfg_.bundle_dir + "/console.txt", cfg_.max_file_bytes, budget_);
        write_headers();
    }

    if (cfg_.plant == "linear") rig_ = std::make_unique<LinearModelPlant>(cfg_.rig, cfg_.linear, cfg_.initial_angle_rad);
    else rig_ = std::make_unique<HingeRig>(cfg_.rig, cfg_.initial_angle_rad);
    history_.push_back(rig_->state());
    const SensorWiring *mag_wiring = cfg_.board.sensor("mag");
    const std::array<int, 3> mag_axes = mag_wiring ? mag_wiring->axes : std::array<int, 3>{1, 2, 3};
    gyro_ = std::make_unique<L3gd20>(gyro_sink_, [this](Time t) { return sensor_input("gyro", t); }, cfg_.gyro);
    accel_ = std::make_unique<Lsm303Accel>(accel_sink_, [this](Time t) { return sensor_input("accel", t); }, cfg_.imu);
    mag_ = std::make_unique<Lsm303Mag>(mag_sink_, [this, mag_axes](Time t) { return mounted(truth_at(t), mag_axes); }, cfg_.imu);
    // A stuck sensor keeps publishing samples (data-ready set) with its last output; a
    // dropped-out one publishes none (data-ready never set).
    gyro_->output_frozen = [this](Time t) { return active_fault("sensor_stuck", "gyro", t) != nullptr; };
    accel_->output_frozen = [this](Time t) { return active_fault("sensor_stuck", "accel", t) != nullptr; };
    gyro_->output_stalled = [this](Time t) { return active_fault("sensor_dropout", "gyro", t) != nullptr; };
    accel_->output_stalled = [this](Time t) { return active_fault("sensor_dropout", "accel", t) != nullptr; };
    for (const auto &f : cfg_.faults) {
        const std::string what = f.type + " " + f.target;
        sched_.at(sched_.add([this, what, f](Time t) {
                      event(t, "fault_start", what);
                      fault_begins(t, f);
                  }),
                  static_cast<Time>(std::llround(f.start_s * 1e9)));
        sched_.at(sched_.add([this, what, f](Time t) {
                      event(t, "fault_end", what);
                      if (f.type == "irq_stuck") drive_irq(Stm32f072::irq_block(f.target)->irq, t);
                  }),
                  static_cast<Time>(std::llround(f.end_s * 1e9)));
    }

    Stm32f072::Host chip_host{
        [this](unsigned line, bool level) {
            irq_level_[line] = level;
            // The time of the model activity that drives it: a scheduled event's own time, else the access.
            drive_irq(line, sched_.running_at() != kNever ? sched_.running_at() : access_t_);
        },
        [this](uint64_t hz) { host_.set_cpu_clock_hz(host_.ctx, hz); },
        [this](Time t, Stm32f0Rcc::ResetCause cause, const char *why) {
            event(t, "reset_request", why);
            pending_reset_ = cause;
            host_.request_reset(host_.ctx);
        },
        [this](uint32_t a, void *buf, unsigned n) { return host_.mem_read(host_.ctx, a, buf, n) == 0; },
        [this](uint32_t a, const void *buf, unsigned n) { return host_.mem_write(host_.ctx, a, buf, n) == 0; },
        [this](uint32_t off, const void *buf, unsigned n) { return host_.flash_store(host_.ctx, off, buf, n) == 0; },
    };
    RccTiming rcc_timing;
    if (cfg_.board.crystal_hz) rcc_timing.hse_hz = cfg_.board.crystal_hz;
    chip_ = std::make_unique<Stm32f072>(*this, sched_, i2c1_bus_, chip_host, rcc_timing);
    // A board without a crystal: HSEON never brings HSERDY (as if the crystal had failed).
    chip_->rcc.crystal_fails = [this](Time t) { return cfg_.board.crystal_hz == 0 || fault_active("crystal_failure", "hse", t); };
    wire_sensors();
    wire_escs();
    wire_link();

    // The link partner's bytes, each one frame time after the previous at the bench's baud.
    // A message that is due while the previous one is still on the wire waits for it.
    const Time frame_ns = static_cast<Time>(std::llround(10.0 * 1e9 / cfg_.link_baud));
    std::vector<TimedBytes> tx_sorted = cfg_.link_tx;
    Time line_free = 0;
    for (auto &tx : tx_sorted)  // a delayed link holds what is sent in its window back by `value` seconds
        if (const FaultSpec *f = active_fault("link_delay", "rx", tx.t_ns)) tx.t_ns += static_cast<Time>(std::llround(f->value * 1e9));
    std::stable_sort(tx_sorted.begin(), tx_sorted.end(), [](const auto &a, const auto &b) { return a.t_ns < b.t_ns; });
    for (const auto &tx : tx_sorted) {
        Time t = std::max(tx.t_ns, line_free);
        event(t, "link_tx", tx.what);
        for (uint8_t b : tx.bytes) rx_queue_.emplace_back(t += frame_ns, b);
        line_free = t;
    }
    rx_event_ = sched_.add([this](Time t) { deliver_link_byte(t); });
    if (!rx_queue_.empty()) sched_.at(rx_event_, rx_queue_.front().first);
    end_event_ = sched_.add([this](Time t) { finish(t, "duration"); });
    irq_refresh_event_ = sched_.add([this](Time t) {
        for (unsigned line = 0; line < HIL_BRIDGE_NUM_IRQS; ++line) {
            host_.set_irq(host_.ctx, line, 0);
            drive_irq(line, t);
        }
    });
    sched_.at(end_event_, static_cast<Time>(std::llround(cfg_.duration_s * 1e9)));
}

// Board wiring: each sensor on its bus at its address or chip select, its data-ready line on
// its pin; each I2C bus with the faults of its lines.
void Session::wire_sensors() {
    const auto faults_of = [this](const std::string &role) {
        return [this, role](const char *type, Time t) { return active_fault(type, role, t); };
    };
    const auto read_event = [this](const char *kind, uint8_t reg_of_interest, uint8_t mask) {
        return [this, kind, reg_of_interest, mask](Time t, uint8_t reg) {
            if ((reg & mask) == reg_of_interest) event(t, kind, std::string(kind) == "gyro_read" ? "OUT_X_L" : "OUT_X_L_A");
        };
    };
    for (const SensorWiring &s : cfg_.board.sensors) {
        I2cTarget *chip = s.role == "gyro" ? static_cast<I2cTarget *>(gyro_.get())
                          : s.role == "accel" ? static_cast<I2cTarget *>(accel_.get())
                                              : static_cast<I2cTarget *>(mag_.get());
        std::function<void(Time, uint8_t)> on_read = [](Time, uint8_t) {};
        if (s.role == "gyro") on_read = read_event("gyro_read", l3gd20::OUT_X_L, s.bus.rfind("spi", 0) == 0 ? 0x3F : 0x7F);
        if (s.role == "accel") on_read = read_event("accel_read", lsm303::OUT_X_L_A, 0x7F);
        if (s.bus.rfind("spi", 0) == 0) {  // the L3GD20 (the loader allows no other chip on SPI)
            const BusWiring &w = *cfg_.board.bus(s.bus);
            const auto pin = [](const BoardPin &p) { return Stm32f072::SpiPin{static_cast<unsigned>(p.port), p.pin, p.af}; };
            auto spi_read = [on_read](Time t, uint8_t command) {
                if (command & kSpiReadBit) on_read(t, command);
            };
            spi_probe_ = std::make_unique<SpiProbe>(*gyro_, spi_read, [this, role = s.role](Time t) { return fault_active("device_absent", role, t); });
            chip_->attach_spi({static_cast<unsigned>(s.bus[3] - '0'), pin(w.sck), pin(w.miso), pin(w.mosi),
                               static_cast<unsigned>(s.cs.port), s.cs.pin}, *spi_probe_);
        } else {
            const BusWiring *w = cfg_.board.bus(s.bus);
            Stm32f0I2c &block = i2c_block(s.bus);
            i2c_probes_.push_back(std::make_unique<I2cProbe>(
                static_cast<uint8_t>(s.address), *chip, on_read, faults_of(s.role), [&block] { return block.scl_period(); },
                [this, w] { return routed(w->scl) && routed(w->sda); }, *this));
            i2c_bus(s.bus).attach(static_cast<uint8_t>(s.address), i2c_probes_.back().get());
        }
        if (!s.data_ready.wired()) continue;
        const BoardPin p = s.data_ready;
        const auto drive = [this, p](Time t, bool level) { chip_->gpio[p.port]->drive(p.pin, level, t); };
        if (s.role == "gyro") gyro_->attach_drdy(sched_, drive);
        else if (s.role == "accel") accel_->attach_int1(sched_, drive);
    }
    // A disturbance hits the address or byte whose time on the lines overlaps the window.
    // Installed only for a case that has one: the controller asks at every byte.
    for (const BusWiring &w : cfg_.board.buses) {
        if (w.bus.rfind("i2c", 0) != 0) continue;
        const std::string bus = w.bus;
        I2cBus &lines = i2c_bus(bus);
        lines.sda_low_until = [this, bus](Time t) {
            const FaultSpec *f = active_fault("sda_low", bus, t);
            return f ? static_cast<Time>(std::llround(f->end_s * 1e9)) : t;
        };
        const bool disturbed = std::any_of(cfg_.faults.begin(), cfg_.faults.end(), [&](const FaultSpec &f) {
            return f.target == bus && (f.type == "i2c_arbitration_lost" || f.type == "i2c_bus_error");
        });
        if (disturbed) lines.disturbance = [this, bus](Time from, Time to) {
            const double from_s = to_seconds(from), to_s = to_seconds(to);
            for (const auto &f : cfg_.faults) {
                if (f.target != bus || f.end_s <= from_s || f.start_s >= to_s) continue;
                if (f.type == "i2c_arbitration_lost") return I2cBus::LineFault::arbitration_lost;
                if (f.type == "i2c_bus_error") return I2cBus::LineFault::bus_error;
            }
            return I2cBus::LineFault::none;
        };
    }
}

// Each ESC input follows its timer channel: the plant reaches the moment a wave changes.
void Session::wire_escs() {
    std::vector<Stm32f0Tim *> hooked;
    for (const EscWiring &e : cfg_.board.escs) {
        Stm32f0Tim *tim = chip_->timer(e.timer);
        escs_.push_back({&e, tim});
        if (std::find(hooked.begin(), hooked.end(), tim) != hooked.end()) continue;
        hooked.push_back(tim);
        const std::string name = tim->name();
        tim->on_wave = [this](Time t, unsigned ch, PwmWave w) {
            advance_plant(t);
            if (recording()) {  // a CCR written in a loop changes the wave each time
                char b[96];
                std::snprintf(b, sizeof b, "ch%u high %.3f us period %.3f us", ch + 1, w.high_s * 1e6, w.period_s * 1e6);
                event(t, "pwm_wave", b);
            }
            apply_esc_inputs();
        };
        tim->on_compare_write = [this, name](Time t, unsigned ch) {
            if (recording()) event(t, "ccr_write", name + " CCR" + std::to_string(ch + 1));
        };
        tim->on_compare_load = [this, name](Time t) {
            if (recording()) event(t, "pwm_load", name + " update loaded CCR");
        };
    }
}

void Session::wire_link() {
    link_usart_ = cfg_.board.link.usart ? chip_->usart(cfg_.board.link.usart) : nullptr;
    console_usart_ = cfg_.board.console.usart ? chip_->usart(cfg_.board.console.usart) : nullptr;
    if (link_usart_) link_usart_->on_transmit = [this](Time t, uint8_t b) { on_uart_tx(t, b); };
    if (console_usart_ && console_usart_ != link_usart_)
        console_usart_->on_transmit = [this](Time t, uint8_t b) {
            if (console_ && routed(cfg_.board.console.tx)) console_.put(b >= 0x20 && b < 0x7F ? static_cast<char>(b) : b == '\n' ? '\n' : '.');
        };
}

I2cBus &Session::i2c_bus(const std::string &bus) { return bus == "i2c2" ? chip_->i2c2_bus : i2c1_bus_; }
Stm32f0I2c &Session::i2c_block(const std::string &bus) { return bus == "i2c2" ? chip_->i2c2 : chip_->i2c1; }
bool Session::routed(const BoardPin &p) const { return p.wired() && chip_->gpio[p.port]->routed(p.pin, p.af); }

void Session::drive_irq(unsigned line, Time t) {
    bool stuck = false;
    for (const auto &f : cfg_.faults)
        stuck = stuck || (f.type == "irq_stuck" && Stm32f072::irq_block(f.target)->irq == line && f.active(to_seconds(t)));
    const bool level = irq_level_[line] || stuck;
    host_.set_irq(host_.ctx, line, level ? 1 : 0);
    if (level != irq_seen_[line]) {  // for the timing views (hil export): IRQ line changes
        irq_seen_[line] = level;
        irq_raises_ += level;
        if (recording()) event(t, "irq", "line " + std::to_string(line) + (level ? " 1" : " 0"));
    }
}

// One-shot effects at a fault's start; the lasting ones are checked where they act.
void Session::fault_begins(Time t, const FaultSpec &f) {
    if (f.type == "crystal_failure") {
        chip_->rcc.crystal_stopped(t);  // a crystal that was running stops now
    } else if (f.type == "mcu_reset") {
        pending_reset_ = f.target == "power" ? Stm32f0Rcc::ResetCause::PowerOn : Stm32f0Rcc::ResetCause::Pin;
        if (f.target == "power") {  // a brown-out: SRAM does not keep its contents
            const std::vector<uint8_t> zeros(kSramBytes, 0);
            host_.mem_write(host_.ctx, kSramBase, zeros.data(), static_cast<unsigned>(zeros.size()));
        }
        host_.request_reset(host_.ctx);
    } else if (f.type == "flash_corrupt") {
        uint8_t b = 0;
        host_.mem_read(host_.ctx, 0x08000000u + kParamPageOffset + kCorruptByte, &b, 1);
        b ^= 0x01;
        host_.flash_store(host_.ctx, kParamPageOffset + kCorruptByte, &b, 1);
        event(t, "flash", "fault: bit 0 of the parameter page's byte 12 flipped");
    } else if (f.type == "irq_stuck") {
        drive_irq(Stm32f072::irq_block(f.target)->irq, t);
    }
}

void Session::write_headers() {
    const auto header = [](CappedFile &f, const char *text) { f.write(text, std::strlen(text)); };
    header(trace_, "t_s,reference_rad,angle_rad,rate_rad_s,disturbance_N_m,esc1_us,esc2_us,esc3_us,esc4_us,"
                   "fw_reference_rad,fw_angle_rad,fw_rate_rad_s,fw_command,fw_disturbance,fw_mode,fw_status,"
                   "fw_faults,fw_loop,fw_work_us,fw_stack_free\n");
    header(events_, "t_ns\tkind\tdetail\n");
    header(uart_, "t_ns\tbyte\tchar\n");
}

Session::~Session() { finish(plant_t_, "emulator exit"); }


const FaultSpec *Session::active_fault(const char *type, const std::string &target, Time t) const {
    const double t_s = to_seconds(t);
    for (const auto &f : cfg_.faults)
        if (f.type == type && f.target == target && f.active(t_s)) return &f;
    return nullptr;
}

bool Session::fault_active(const char *type, const std::string &target, Time t) const {
    return active_fault(type, target, t) != nullptr;
}

// What a sensor's sensing element sees at t: the rig's motion, with the input faults
// (bias, scale, extra noise, saturation) applied in physical units, so the chip
// quantises and saturates them as it would a real input.
SensorTruth Session::sensor_input(const char *sensor, Time t) {
    const SensorWiring *wiring = cfg_.board.sensor(sensor);
    SensorTruth s = wiring ? mounted(truth_at(t), wiring->axes) : truth_at(t);
    const bool gyro = std::strcmp(sensor, "gyro") == 0;
    double *v = gyro ? s.rate_rad_s : s.specific_force_m_s2;
    const double unit = gyro ? kRadPerDegree : kStandardGravity_m_s2;  // value is in dps or g
    if (const FaultSpec *f = active_fault("sensor_scale", sensor, t))
        for (int a = 0; a < 3; ++a) v[a] *= 1.0 + f->value;
    for (const char *offset : {"sensor_bias", "sensor_spike"})
        if (const FaultSpec *f = active_fault(offset, sensor, t))
            for (int a = 0; a < 3; ++a) v[a] += f->value * unit;
    if (const FaultSpec *f = active_fault("sensor_drift", sensor, t))
        for (int a = 0; a < 3; ++a) v[a] += f->value * unit * (to_seconds(t) - f->start_s);
    if (const FaultSpec *f = active_fault("sensor_noise", sensor, t)) {
        const uint64_t k = static_cast<uint64_t>(t / 100'000);  // a new draw every 100 us of virtual time
        for (int a = 0; a < 3; ++a) v[a] += f->value * unit * gaussian(cfg_.seed ^ 0xFA17u, static_cast<uint64_t>(a), k);
    }
    if (gyro && active_fault("sensor_saturated", sensor, t)) s.rate_rad_s[0] = kSaturatingRate_rad_s;
    return s;
}

void Session::apply_esc_inputs() {
    for (const Esc &esc : escs_) {
        const EscWiring &e = *esc.wiring;
        PwmWave w = routed(e.pin) ? esc.timer->wave(e.channel - 1) : PwmWave{};
        const std::string motor = std::to_string(e.motor);
        if (fault_active("motor_out", motor, plant_t_)) w = PwmWave{};  // the ESC sees no signal
        if (const FaultSpec *f = active_fault("esc_stuck", motor, plant_t_)) w.high_s = f->value * 1e-6;
        if (const FaultSpec *f = active_fault("weak_motor", motor, plant_t_); f && w.high_s > cfg_.rig.esc_min_pulse_s)
            w.high_s = cfg_.rig.esc_min_pulse_s + f->value * (w.high_s - cfg_.rig.esc_min_pulse_s);  // value of the thrust command
        rig_->set_esc_input(e.motor - 1, w.high_s, w.period_s);
    }
}

void Session::advance_plant(Time t) {
    if (cfg_.null_plant) {  // benchmark baseline: time passes, nothing moves, nothing is written
        if (t > plant_t_) plant_t_ = t - (t - plant_t_) % step_ns_;
        return;
    }
    while (plant_t_ + step_ns_ <= t) {
        const double t_s = to_seconds(plant_t_);
        rig_->set_disturbance(value_at(cfg_.disturbance_N_m, t_s, 0.0));
        if (!cfg_.faults.empty()) apply_esc_inputs();
        rig_->step();
        plant_t_ += step_ns_;
        const RigState &s = rig_->state();
        history_.push_back(s);
        if (history_.size() > kHistorySteps) history_.pop_front();
        if (!trace_) continue;
        const double now_s = to_seconds(plant_t_);
        Line row;
        row.fixed(now_s, 6).ch(',').num(value_at(cfg_.reference_rad, now_s, 0.0), 6).ch(',');
        row.num(s.angle_rad, 9).ch(',').num(s.rate_rad_s, 9).ch(',').num(s.disturbance_N_m, 6);
        for (double pulse : s.pulse_s) row.ch(',').fixed(pulse * 1e6, 3);
        for (float v : {telemetry_.reference_rad, telemetry_.angle_rad, telemetry_.rate_rad_s, telemetry_.command,
                        telemetry_.disturbance})
            row.ch(',').num(static_cast<double>(v), 6);
        for (uint64_t v : {uint64_t{telemetry_.mode}, uint64_t{telemetry_.status}, uint64_t{telemetry_.faults},
                           uint64_t{telemetry_.loop_count}, uint64_t{telemetry_.work_us}, uint64_t{telemetry_.stack_free}})
            row.ch(',').u(v);
        row.write(trace_);
    }
}

SensorTruth Session::truth_at(Time t) {
    advance_plant(t);
    // The newest plant state at or before t (the plant may already be past t).
    const Time newest = plant_t_;
    const Time back = (newest - t) / step_ns_ + ((newest - t) % step_ns_ ? 1 : 0);
    const size_t n = history_.size();
    const size_t idx = static_cast<size_t>(back) < n ? n - 1 - static_cast<size_t>(back) : 0;
    return history_[idx].imu;
}

void Session::deliver_link_byte(Time t) {
    while (!rx_queue_.empty() && rx_queue_.front().first <= t) {
        const auto [when, byte] = rx_queue_.front();
        rx_queue_.pop_front();
        if (fault_active("link_lost", "rx", when)) continue;  // the cable is cut: the byte never arrives
        const uint8_t b = fault_active("link_corrupt", "rx", when) ? static_cast<uint8_t>(byte ^ 0x10u) : byte;  // one bit flipped
        if (link_usart_ && routed(cfg_.board.link.rx)) link_usart_->receive(when, b, cfg_.link_baud);
        else event(when, "uart_rx_lost", cfg_.board.link.rx.name() + " not routed to USART" + std::to_string(cfg_.board.link.usart) + "_RX");
    }
    if (!rx_queue_.empty()) sched_.at(rx_event_, rx_queue_.front().first);
}

void Session::on_uart_tx(Time t, uint8_t byte) {
    if (!routed(cfg_.board.link.tx)) return;  // the pin is not driven by the USART's TX
    const bool printable = byte >= 0x20 && byte < 0x7F;
    if (uart_) Line().i(t).ch('\t').hex2(byte).ch('\t').ch(printable ? static_cast<char>(byte) : '.').write(uart_);
    if (console_ && console_usart_ == link_usart_)
        console_.put(printable || byte == '\n' ? static_cast<char>(byte) : '.');  // as console_text() renders it
    // A frame's bytes come back to back; a gap this long means the sender stopped mid-frame.
    constexpr Time kFrameGap_ns = 1'000'000;
    if (t - last_tx_byte_ns_ > kFrameGap_ns) tx_parser_.resync();
    last_tx_byte_ns_ = t;
    hlink::Frame f;
    if (!tx_parser_.feed(byte, f)) return;
    char b[160];
    if (f.type == hlink::MsgType::Telemetry && f.len == sizeof(hlink::Telemetry)) {
        advance_plant(t);
        std::memcpy(&telemetry_, f.payload, sizeof telemetry_);
        ++telemetry_frames_;
        fw_.max_work_us = std::max<uint32_t>(fw_.max_work_us, telemetry_.work_us);
        fw_.min_stack_free = std::min<uint32_t>(fw_.min_stack_free, telemetry_.stack_free);
    } else if (f.type == hlink::MsgType::Boot && f.len == sizeof(hlink::Boot)) {
        ++boot_frames_;
        std::memcpy(&fw_.boot, f.payload, sizeof fw_.boot);
        std::snprintf(b, sizeof b, "protocol %u firmware %u faults 0x%04X reset_flags 0x%02X param_source %u", fw_.boot.protocol,
                      fw_.boot.firmware_version, fw_.boot.faults, fw_.boot.reset_flags, fw_.boot.param_source);
        event(t, "fw_boot", b);
    } else if (f.type == hlink::MsgType::Boot) {
        ++boot_frames_;
        event(t, "fw_boot", "payload of " + std::to_string(f.len) + " bytes: not protocol 3");
    } else if (f.type == hlink::MsgType::ParamValue && f.len == sizeof(hlink::ParamValue)) {
        hlink::ParamValue v;
        std::memcpy(&v, f.payload, sizeof v);
        const hlink::ParamSpec *spec = hlink::param_spec(v.id);
        if (spec && v.known) fw_.params[spec->name] = v.value;
        std::snprintf(b, sizeof b, "%s %.9g%s", spec ? spec->name : "?", static_cast<double>(v.value), v.known ? "" : " (unknown id)");
        event(t, "fw_param", b);
    } else if (f.type == hlink::MsgType::ParamsSaved && f.len == sizeof(hlink::ParamsSaved)) {
        hlink::ParamsSaved saved;
        std::memcpy(&saved, f.payload, sizeof saved);
        fw_.save_results.push_back(saved.result);
        std::snprintf(b, sizeof b, "result %u sequence %" PRIu32, saved.result, saved.sequence);
        event(t, "fw_params_saved", b);
    } else if (f.type == hlink::MsgType::FaultReport && f.len == sizeof(hlink::FaultReport)) {
        hlink::FaultReport r;
        std::memcpy(&r, f.payload, sizeof r);
        ++fw_.fault_reports;
        std::snprintf(b, sizeof b, "exception %" PRIu32 " pc 0x%08" PRIX32 " lr 0x%08" PRIX32 " xpsr 0x%08" PRIX32 " count %" PRIu32,
                      r.exception, r.pc, r.lr, r.xpsr, r.count);
        event(t, "fw_fault_report", b);
    }
}

void Session::event(Time t, const char *kind, const std::string &text) {
    if (!events_) return;
    Line().i(t).ch('\t').str(kind, std::strlen(kind)).ch('\t').str(text.data(), text.size()).write(events_);
}

void Session::guest_error(Time t, uint32_t addr, const std::string &what) {
    report(Finding::guest_error, t, addr, what, GapScope::access);
}

void Session::unmodelled(Time t, uint32_t addr, const std::string &what, GapScope scope) {
    report(Finding::unmodelled, t, addr, what, scope);
}

void Session::report(Finding kind, Time t, uint32_t addr, const std::string &what, GapScope scope, const char *device) {
    if (debugger_access_) return;  // the debugger's, not the firmware's: neither kind
    const Stm32f072::BlockAt at = device ? Stm32f072::BlockAt{device, 0}
                                  : chip_   ? chip_->block_at(addr)
                                            : Stm32f072::BlockAt{"none", addr};
    const bool whole_block = scope == GapScope::block;
    // The PC is asked for only when it is part of the key: unwinding it costs a TB lookup.
    uint32_t pc = whole_block ? 0 : host_.guest_pc(host_.ctx);
    const uint64_t n = findings_.count({kind, at.name, whole_block ? 0 : addr - at.base, pc, whole_block}, t);
    if (n > (whole_block ? 1 : FindingCounter::kLoggedPerKey)) return;
    if (whole_block) pc = host_.guest_pc(host_.ctx);
    char b[160];
    int len = std::snprintf(b, sizeof b, "addr 0x%08X pc 0x%08X: ", addr, pc);
    std::string line(b, static_cast<size_t>(len));
    line += what;
    if (access_.active && access_.addr == addr) {
        len = access_.write ? std::snprintf(b, sizeof b, " (write 0x%08X, size %u)", access_.value, access_.size)
                            : std::snprintf(b, sizeof b, " (read, size %u)", access_.size);
        line.append(b, static_cast<size_t>(len));
    }
    if (whole_block) line += " (reported once for the block; every access to it is counted)";
    else if (n == FindingCounter::kLoggedPerKey)
        line += " (logged " + std::to_string(n) + " times: further reports of this block, register and PC are only counted)";
    event(t, finding_name(kind), line);
    if (++findings_logged_ <= kGuestErrorsToStderr)
        std::fprintf(stderr, "hil: %s at %.6f s: %s\n", kind == Finding::unmodelled ? "unmodelled" : "guest error", to_seconds(t),
                     line.c_str());
}

// The guest's accesses come from QEMU's vCPU thread; an attached debugger's (the gdbstub,
// the monitor's x and xp) from its main loop, where no vCPU is current and guest_pc answers
// 0 (QEMU 7.2's MemTxAttrs carry no debug bit). Once an access with a PC has named the vCPU
// thread, every later access is told apart by its thread alone, without unwinding a PC.
bool Session::from_debugger() {
    const pthread_t self = pthread_self();
    if (vcpu_known_) return !pthread_equal(self, vcpu_thread_);
    if (host_.guest_pc(host_.ctx) == 0) return true;
    vcpu_thread_ = self;
    vcpu_known_ = true;
    return false;
}

void Session::after_activity() {
    const Time next = sched_.next();
    if (next != kNever) host_.call_me_at(host_.ctx, next);
}

bool Session::bus_error_injected(uint32_t addr, Time now) {
    for (const auto &f : cfg_.faults) {
        if (f.type != "bus_error" || !f.active(to_seconds(now))) continue;
        const uint32_t base = Stm32f072::irq_block(f.target)->base;
        if (addr >= base && addr < base + 0x400) {
            event(now, "bus_error", "fault: access to " + f.target + " answered with a bus error");
            return true;
        }
    }
    return false;
}

int Session::read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    if (from_debugger()) {  // what the registers hold, without the effects of a read
        ++debugger_accesses_;
        debugger_access_ = true;
        const bool ok = chip_->peek(addr, size, now, value);
        debugger_access_ = false;
        after_activity();  // a model settled to now may have moved its next event
        return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
    }
    ++accesses_;
    access_t_ = now;
    if (!cfg_.faults.empty() && bus_error_injected(addr, now)) return HIL_BUS_ERROR;
    const Access outer = access_;  // a DMA read of the system-memory window comes back in here
    access_ = {true, false, addr, 0, size};
    const bool ok = chip_->read(addr, size, now, value);
    access_ = outer;
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

int Session::write(uint32_t addr, unsigned size, uint32_t value, Time now) {
    const bool debugger = from_debugger();  // a debugger's write is the user's: done, not counted
    if (debugger) {
        ++debugger_accesses_;
    } else {
        ++accesses_;
        ++writes_;
    }
    debugger_access_ = debugger;
    access_t_ = now;
    if (!debugger && !cfg_.faults.empty() && bus_error_injected(addr, now)) return HIL_BUS_ERROR;
    // Pin routing changes what the ESCs see: the plant must first reach this moment.
    if (addr >= kGpioBase) advance_plant(now);
    const Access outer = access_;
    access_ = {true, true, addr, value, size};
    const bool ok = chip_->write(addr, size, value, now);
    access_ = outer;
    debugger_access_ = false;
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

void Session::on_timer(Time now) {
    ++timer_calls_;
    access_t_ = now;
    sched_.run_due(now);
    chip_->service_dma(now);
    after_activity();
}

void Session::on_reset(Time now) {
    access_t_ = now;
    advance_plant(now);  // the reset changes the pins: the plant first reaches this moment
    if (powered_) {
        ++resets_;
        const char *why = pending_reset_ == Stm32f0Rcc::ResetCause::Iwdg  ? "system reset by the independent watchdog"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::Wwdg ? "system reset by the window watchdog"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::Pin ? "system reset by the NRST pin (fault)"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::PowerOn ? "power-on reset after a brown-out (fault)"
                                                                           : "system reset (SYSRESETREQ)";
        if (pending_reset_ == Stm32f0Rcc::ResetCause::Iwdg || pending_reset_ == Stm32f0Rcc::ResetCause::Wwdg) ++watchdog_resets_;
        event(now, "reset", why);
        chip_->system_reset(now, pending_reset_);
        pending_reset_ = Stm32f0Rcc::ResetCause::Software;
        // QEMU's NVIC forgets its input levels when it resets (after this device): a line
        // still held must pend again once the reset is over.
        sched_.at(irq_refresh_event_, now);
    } else {
        powered_ = true;
        event(now, "reset", "power-on");
        chip_->system_reset(now, Stm32f0Rcc::ResetCause::PowerOn);
        host_.set_cpu_clock_hz(host_.ctx, chip_->rcc.hclk_hz());
    }
    after_activity();
}

// What the firmware said about itself over the link, for the criteria (firmware.*).
std::string Session::firmware_json() const {
    std::string j = "{";
    char b[160];
    std::snprintf(b, sizeof b, "\"boots\": %" PRIu32 ", \"fault_reports\": %" PRIu32, boot_frames_, fw_.fault_reports);
    j += b;
    if (boot_frames_) {
        std::snprintf(b, sizeof b, ", \"boot_faults\": %u, \"boot_reset_flags\": %u, \"boot_param_source\": %u",
                      fw_.boot.faults, fw_.boot.reset_flags, fw_.boot.param_source);
        j += b;
    }
    if (telemetry_frames_) {
        std::snprintf(b, sizeof b, ", \"max_work_us\": %" PRIu32 ", \"min_stack_free_bytes\": %" PRIu32 ", \"last_faults\": %u",
                      fw_.max_work_us, fw_.min_stack_free, static_cast<unsigned>(telemetry_.faults));
        j += b;
    }
    if (!fw_.save_results.empty()) {
        std::snprintf(b, sizeof b, ", \"saves\": %zu, \"last_save_result\": %u", fw_.save_results.size(),
                      fw_.save_results.back());
        j += b;
    }
    j += ", \"param\": {";
    bool first = true;
    for (const auto &[name, value] : fw_.params) {
        std::snprintf(b, sizeof b, "%s\"%s\": %.9g", first ? "" : ", ", name.c_str(), static_cast<double>(value));
        j += b;
        first = false;
    }
    return j + "}}";
}

// The most counted keys of the reports (block names are the models' own: nothing to escape).
std::string Session::findings_json() const {
    std::string j = "{\"keys\": " + std::to_string(findings_.keys()) + ", \"logged_per_key\": " +
                    std::to_string(FindingCounter::kLoggedPerKey) + ", \"top\": [";
    bool first = true;
    for (const FindingCounter::Row &r : findings_.top(kFindingRowsInStatus)) {
        char reg[16] = "*", pc[16] = "*";  // a whole block's row: every register, every PC
        if (!r.key.whole_block) {
            std::snprintf(reg, sizeof reg, "0x%03X", r.key.reg);
            std::snprintf(pc, sizeof pc, "0x%08X", r.key.pc);
        }
        char b[256];
        std::snprintf(b, sizeof b,
                      "%s\n  {\"kind\": \"%s\", \"block\": \"%s\", \"register\": \"%s\", \"pc\": \"%s\", \"count\": %" PRIu64
                      ", \"first_s\": %.9f}",
                      first ? "" : ",", finding_name(r.key.kind), r.key.block, reg, pc, r.count, to_seconds(r.first));
        j += b;
        first = false;
    }
    return j + "]}";
}

void Session::finish(Time now, const char *why) {
    if (finished_) return;
    finished_ = true;
    advance_plant(now);
    event(now, "end", why);
    uint64_t instructions = 0, sleeps = 0;
    host_.cpu_stats(host_.ctx, &instructions, &sleeps);
    std::string capped;  // the recorded files that reached their cap (fixed names: nothing to escape)
    for (const CappedFile *f : {&trace_, &events_, &uart_, &console_})
        if (f->capped()) capped += (capped.empty() ? "\"" : ", \"") + f->name() + "\"";
    std::FILE *st = std::fopen((cfg_.bundle_dir + "/status.json").c_str(), "w");
    if (st) {
        std::fprintf(st,
                     "{\n \"ended\": \"%s\",\n \"virtual_s\": %.9f,\n \"bus_accesses\": %" PRIu64
                     ",\n \"unmodelled_accesses\": %" PRIu64 ",\n \"guest_errors\": %" PRIu64 ",\n \"debugger_accesses\": %" PRIu64
                     ",\n \"findings\": %s"
                     ",\n \"resets\": %" PRIu64 ",\n \"timer_callbacks\": %" PRIu64
                     ",\n \"telemetry_frames\": %" PRIu32 ",\n \"boot_frames\": %" PRIu32
                     ",\n \"link_frames_dropped\": %" PRIu32 ",\n \"watchdog_resets\": %" PRIu64
                     ",\n \"guest_instructions\": %" PRIu64 ",\n \"guest_sleeps\": %" PRIu64 ",\n \"irq_raises\": %" PRIu64
                     ",\n \"bus_writes\": %" PRIu64 ",\n \"capped\": [%s]"
                     ",\n \"firmware\": %s\n}\n",
                     why, to_seconds(now), accesses_, findings_.total(Finding::unmodelled), findings_.total(Finding::guest_error),
                     debugger_accesses_, findings_json().c_str(), resets_, timer_calls_, telemetry_frames_,
                     boot_frames_, tx_parser_.dropped(), watchdog_resets_, instructions, sleeps, irq_raises_,
                     writes_, capped.c_str(), firmware_json().c_str());
        std::fclose(st);
    }
    for (CappedFile *f : {&trace_, &events_, &uart_, &console_}) f->close();
    sched_.cancel(end_event_);
    sched_.cancel(rx_event_);
    host_.request_shutdown(host_.ctx);
}

}  // namespace hil
