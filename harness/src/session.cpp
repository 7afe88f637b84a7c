// SPDX-License-Identifier: MIT
// The in-emulator bench: routes the bridge's bus accesses to the chip models,
// runs scheduled events in virtual-time order, steps the rig when a sensor is
// sampled or an actuator changes, talks to the firmware over USART1, and
// records the trace, the event log and the UART bytes into the bundle.
#include "session.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstring>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hil {

namespace {
constexpr uint8_t kGyroAddress = 0x6B;   // L3GD20 with SDO high
constexpr uint8_t kAccelAddress = 0x19;  // LSM303DLHC accelerometer
constexpr uint8_t kMagAddress = 0x1E;    // LSM303DLHC magnetometer
constexpr size_t kHistorySteps = 256;
constexpr uint64_t kGuestErrorsToStderr = 20;
// ESC i is wired to TIM3 channel i on these pins, alternate function 1 (STM32F072 datasheet table 14).
struct EscPin { int port; unsigned pin; };
constexpr EscPin kEscPins[4] = {{0, 6}, {0, 7}, {1, 0}, {1, 1}};
constexpr unsigned kTim3Af = 1, kUsart1Af = 1;
constexpr unsigned kUsart1TxPin = 9, kUsart1RxPin = 10;  // PA9, PA10

FILE *open_or_throw(const std::string &path) {
    FILE *f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path);
    std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
    return f;
}
}  // namespace

Session::Session(const hil_host &host, const std::string &config_path) : host_(host) {
    std::ifstream in(config_path);
    if (!in) throw std::runtime_error("cannot read run configuration " + config_path);
    std::stringstream ss;
    ss << in.rdbuf();
    cfg_ = run_config_from_json(ss.str());
    step_ns_ = static_cast<Time>(std::llround(cfg_.rig.step_s * 1e9));

    if (cfg_.record) {
        trace_ = open_or_throw(cfg_.bundle_dir + "/trace.csv");
        events_ = open_or_throw(cfg_.bundle_dir + "/events.tsv");
        uart_ = open_or_throw(cfg_.bundle_dir + "/uart1_tx.tsv");
        write_headers();
    }

    if (cfg_.plant == "linear") rig_ = std::make_unique<LinearModelPlant>(cfg_.rig, cfg_.linear, cfg_.initial_angle_rad);
    else rig_ = std::make_unique<HingeRig>(cfg_.rig, cfg_.initial_angle_rad);
    history_.push_back(rig_->state());
    const TruthFn truth = [this](Time t) { return truth_at(t); };
    gyro_ = std::make_unique<L3gd20>(*this, truth, cfg_.gyro);
    accel_ = std::make_unique<Lsm303Accel>(*this, truth, cfg_.imu);
    mag_ = std::make_unique<Lsm303Mag>(*this, truth, cfg_.imu);
    // A stuck sensor keeps publishing samples (data-ready set) with its last output.
    gyro_->output_frozen = [this](Time t) { return fault_active("sensor_stuck", "gyro", t); };
    accel_->output_frozen = [this](Time t) { return fault_active("sensor_stuck", "accel", t); };
    const auto absent = [this](const char *device) {
        return [this, device](Time t) { return fault_active("device_absent", device, t); };
    };
    gyro_probe_ = std::make_unique<I2cProbe>(*gyro_, [this](Time t, uint8_t reg) {
        if ((reg & 0x7F) == l3gd20::OUT_X_L) event(t, "gyro_read", "OUT_X_L");
    }, absent("gyro"));
    accel_probe_ = std::make_unique<I2cProbe>(*accel_, [this](Time t, uint8_t reg) {
        if ((reg & 0x7F) == lsm303::OUT_X_L_A) event(t, "accel_read", "OUT_X_L_A");
    }, absent("accel"));
    mag_probe_ = std::make_unique<I2cProbe>(*mag_, [](Time, uint8_t) {}, absent("mag"));
    i2c1_bus_.attach(kGyroAddress, gyro_probe_.get());
    i2c1_bus_.attach(kAccelAddress, accel_probe_.get());
    i2c1_bus_.attach(kMagAddress, mag_probe_.get());
    for (const auto &f : cfg_.faults) {
        const std::string what = f.type + " " + f.target;
        sched_.at(sched_.add([this, what](Time t) { event(t, "fault_start", what); }), static_cast<Time>(std::llround(f.start_s * 1e9)));
        sched_.at(sched_.add([this, what](Time t) { event(t, "fault_end", what); }), static_cast<Time>(std::llround(f.end_s * 1e9)));
    }

    Stm32f072::Host chip_host{
        [this](unsigned line, bool level) {
            host_.set_irq(host_.ctx, line, level ? 1 : 0);
        },
        [this](uint64_t hz) { host_.set_cpu_clock_hz(host_.ctx, hz); },
        [this](Time t, Stm32f0Rcc::ResetCause cause, const char *why) {
            event(t, "reset_request", why);
            pending_reset_ = cause;
            host_.request_reset(host_.ctx);
        },
        [this](uint32_t a, void *buf, unsigned n) { return host_.mem_read(host_.ctx, a, buf, n) == 0; },
        [this](uint32_t a, const void *buf, unsigned n) { return host_.mem_write(host_.ctx, a, buf, n) == 0; },
    };
    chip_ = std::make_unique<Stm32f072>(*this, sched_, i2c1_bus_, chip_host);
    chip_->tim3.on_wave = [this](Time t, unsigned ch, PwmWave w) {
        advance_plant(t);
        char b[96];
        std::snprintf(b, sizeof b, "ch%u high %.3f us period %.3f us", ch + 1, w.high_s * 1e6, w.period_s * 1e6);
        event(t, "pwm_wave", b);
        apply_esc_inputs();
    };
    chip_->tim3.on_compare_write = [this](Time t, unsigned ch) { event(t, "ccr_write", "TIM3 CCR" + std::to_string(ch + 1)); };
    chip_->tim3.on_compare_load = [this](Time t) { event(t, "pwm_load", "TIM3 update loaded CCR"); };
    chip_->usart1.on_transmit = [this](Time t, uint8_t b) { on_uart_tx(t, b); };

    // The link partner's bytes, each one frame time after the previous at the bench's baud.
    // A message that is due while the previous one is still on the wire waits for it.
    const Time frame_ns = static_cast<Time>(std::llround(10.0 * 1e9 / cfg_.link_baud));
    std::vector<TimedBytes> tx_sorted = cfg_.link_tx;
    std::stable_sort(tx_sorted.begin(), tx_sorted.end(), [](const auto &a, const auto &b) { return a.t_ns < b.t_ns; });
    Time line_free = 0;
    for (const auto &tx : tx_sorted) {
        Time t = std::max(tx.t_ns, line_free);
        event(t, "link_tx", tx.what);
        for (uint8_t b : tx.bytes) rx_queue_.emplace_back(t += frame_ns, b);
        line_free = t;
    }
    rx_event_ = sched_.add([this](Time t) { deliver_link_byte(t); });
    if (!rx_queue_.empty()) sched_.at(rx_event_, rx_queue_.front().first);
    end_event_ = sched_.add([this](Time t) { finish(t, "duration"); });
    sched_.at(end_event_, static_cast<Time>(std::llround(cfg_.duration_s * 1e9)));
}

void Session::write_headers() {
    std::fprintf(trace_, "t_s,reference_rad,angle_rad,rate_rad_s,disturbance_N_m,esc1_us,esc2_us,esc3_us,esc4_us,"
                         "fw_reference_rad,fw_angle_rad,fw_rate_rad_s,fw_command,fw_disturbance,fw_mode,fw_faults,fw_loop\n");
    std::fprintf(events_, "t_ns\tkind\tdetail\n");
    std::fprintf(uart_, "t_ns\tbyte\tchar\n");
}

Session::~Session() { finish(plant_t_, "emulator exit"); }

double Session::value_at(const std::vector<TimedValue> &v, double t_s, double initial) {
    double x = initial;
    for (const auto &p : v) {
        if (p.t_s > t_s) break;
        x = p.value;
    }
    return x;
}

bool Session::fault_active(const char *type, const std::string &target, Time t) const {
    const double t_s = to_seconds(t);
    for (const auto &f : cfg_.faults)
        if (f.type == type && f.target == target && f.active(t_s)) return true;
    return false;
}

void Session::apply_esc_inputs() {
    for (unsigned m = 0; m < 4; ++m) {
        const auto &pin = kEscPins[m];
        PwmWave w = chip_->gpio[pin.port]->routed(pin.pin, kTim3Af) ? chip_->tim3.wave(m) : PwmWave{};
        if (fault_active("motor_out", std::to_string(m + 1), plant_t_)) w = PwmWave{};  // the ESC sees no signal
        rig_->set_esc_input(m, w.high_s, w.period_s);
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
        std::fprintf(trace_, "%.6f,%.6g,%.9g,%.9g,%.6g,%.3f,%.3f,%.3f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%u,%u,%" PRIu32 "\n",
                     now_s, value_at(cfg_.reference_rad, now_s, 0.0), s.angle_rad, s.rate_rad_s, s.disturbance_N_m,
                     s.pulse_s[0] * 1e6, s.pulse_s[1] * 1e6, s.pulse_s[2] * 1e6, s.pulse_s[3] * 1e6,
                     static_cast<double>(telemetry_.reference_rad), static_cast<double>(telemetry_.angle_rad),
                     static_cast<double>(telemetry_.rate_rad_s), static_cast<double>(telemetry_.command),
                     static_cast<double>(telemetry_.disturbance),
                     telemetry_.mode, telemetry_.faults, telemetry_.loop_count);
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
        if (chip_->gpio[0]->routed(kUsart1RxPin, kUsart1Af)) chip_->usart1.receive(when, byte, cfg_.link_baud);
        else event(when, "uart_rx_lost", "PA10 not routed to USART1_RX");
    }
    if (!rx_queue_.empty()) sched_.at(rx_event_, rx_queue_.front().first);
}

void Session::on_uart_tx(Time t, uint8_t byte) {
    if (!chip_->gpio[0]->routed(kUsart1TxPin, kUsart1Af)) return;  // the pin is not driven by USART1_TX
    if (uart_) std::fprintf(uart_, "%" PRId64 "\t%02X\t%c\n", t, byte, (byte >= 0x20 && byte < 0x7F) ? byte : '.');
    hlink::Frame f;
    if (!tx_parser_.feed(byte, f)) return;
    if (f.type == hlink::MsgType::Telemetry && f.len == sizeof(hlink::Telemetry)) {
        advance_plant(t);
        std::memcpy(&telemetry_, f.payload, sizeof telemetry_);
        ++telemetry_frames_;
    } else if (f.type == hlink::MsgType::Boot) {
        ++boot_frames_;
        char b[64];
        std::snprintf(b, sizeof b, "protocol %u faults 0x%02X", f.len > 0 ? f.payload[0] : 0, f.len > 1 ? f.payload[1] : 0);
        event(t, "fw_boot", b);
    }
}

void Session::event(Time t, const char *kind, const std::string &text) {
    if (!events_) return;
    std::fprintf(events_, "%" PRId64 "\t%s\t%s\n", t, kind, text.c_str());
}

void Session::guest_error(Time t, uint32_t addr, const std::string &what) {
    ++guest_errors_;
    const uint32_t pc = host_.guest_pc(host_.ctx);
    char b[48];
    std::snprintf(b, sizeof b, "addr 0x%08X pc 0x%08X: ", addr, pc);
    event(t, "guest_error", b + what);
    if (guest_errors_ <= kGuestErrorsToStderr)
        std::fprintf(stderr, "hil: guest error at %.6f s: %s%s\n", to_seconds(t), b, what.c_str());
}

void Session::after_activity() {
    const Time next = sched_.next();
    if (next != kNever) host_.call_me_at(host_.ctx, next);
}

int Session::read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    ++accesses_;
    const bool ok = chip_->read(addr, size, now, value);
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

int Session::write(uint32_t addr, unsigned size, uint32_t value, Time now) {
    ++accesses_;
    const bool ok = chip_->write(addr, size, value, now);
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

void Session::on_timer(Time now) {
    ++timer_calls_;
    sched_.run_due(now);
    chip_->service_dma(now);
    after_activity();
}

void Session::on_reset(Time now) {
    if (powered_) {
        ++resets_;
        const bool watchdog = pending_reset_ == Stm32f0Rcc::ResetCause::Iwdg;
        event(now, "reset", watchdog ? "system reset by the independent watchdog" : "system reset (SYSRESETREQ)");
        chip_->system_reset(now, pending_reset_);
        pending_reset_ = Stm32f0Rcc::ResetCause::Software;
    } else {
        powered_ = true;
        event(now, "reset", "power-on");
        chip_->system_reset(now, Stm32f0Rcc::ResetCause::PowerOn);
        host_.set_cpu_clock_hz(host_.ctx, chip_->rcc.hclk_hz());
    }
    after_activity();
}

void Session::finish(Time now, const char *why) {
    if (finished_) return;
    finished_ = true;
    advance_plant(now);
    event(now, "end", why);
    std::FILE *st = std::fopen((cfg_.bundle_dir + "/status.json").c_str(), "w");
    if (st) {
        std::fprintf(st,
                     "{\n \"ended\": \"%s\",\n \"virtual_s\": %.9f,\n \"bus_accesses\": %" PRIu64
                     ",\n \"guest_errors\": %" PRIu64 ",\n \"resets\": %" PRIu64 ",\n \"timer_callbacks\": %" PRIu64
                     ",\n \"telemetry_frames\": %" PRIu32 ",\n \"boot_frames\": %" PRIu32
                     ",\n \"link_frames_dropped\": %" PRIu32 "\n}\n",
                     why, to_seconds(now), accesses_, guest_errors_, resets_, timer_calls_, telemetry_frames_,
                     boot_frames_, tx_parser_.dropped());
        std::fclose(st);
    }
    for (FILE **f : {&trace_, &events_, &uart_}) {
        if (*f) std::fclose(*f);
        *f = nullptr;
    }
    sched_.cancel(end_event_);
    sched_.cancel(rx_event_);
    host_.request_shutdown(host_.ctx);
}

}  // namespace hil
