// SPDX-License-Identifier: MIT
// The board between the MCU and the world (board_wiring.hpp).
#include "board_wiring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hil/battery.hpp"

namespace hil {

namespace {
// The register a read starts at: the I2C sub-address's bits 6:0 (bit 7 asks for
// auto-increment, L3GD20 and LSM303DLHC datasheets 5.1.1); an SPI command's bits 5:0 (bit 7
// RW, bit 6 MS, L3GD20 5.2).
constexpr uint8_t kI2cRegisterBits = 0x7F;
constexpr uint8_t kSpiRegisterBits = 0x3F;
constexpr uint8_t kSpiReadBit = 0x80;
constexpr double kMicrosecondsPerSecond = 1e6;

bool on_spi(const std::string &bus) { return bus.rfind("spi", 0) == 0; }
bool on_i2c(const std::string &bus) { return bus.rfind("i2c", 0) == 0; }
unsigned bus_number(const std::string &bus) { return static_cast<unsigned>(bus.back() - '0'); }  // spi1 -> 1
Stm32f072::SpiPin spi_pin(const BoardPin &p) { return {static_cast<unsigned>(p.port), p.pin, p.af}; }
}  // namespace

BoardWiring::BoardWiring(const RunConfig &cfg, Stm32f072 &chip, I2cBus &i2c1_lines, Scheduler &sched, BoardSensors &sensors,
                         PlantStepper &plant, const FaultInjector &faults, EventSink &log)
    : cfg_(cfg), chip_(chip), i2c1_lines_(i2c1_lines), sched_(sched), sensors_(sensors), plant_(plant), faults_(faults),
      log_(log) {}

I2cBus &BoardWiring::i2c_bus(const std::string &bus) { return bus == "i2c2" ? chip_.i2c2_bus : i2c1_lines_; }
Stm32f0I2c &BoardWiring::i2c_block(const std::string &bus) { return bus == "i2c2" ? chip_.i2c2 : chip_.i2c1; }
bool BoardWiring::routed(const BoardPin &p) const { return p.wired() && chip_.gpio[p.port]->routed(p.pin, p.af); }

AnswersAt BoardWiring::answers_of(const std::string &role) const {
    return [this, role](Time t) {
        DeviceAnswers a(t);
        faults_.apply(role, t, a);
        return a;
    };
}

// The read of a sample register, as the event that starts a control period.
std::function<void(Time, uint8_t)> BoardWiring::data_read_event(const char *kind, const char *reg_name, uint8_t reg, uint8_t mask) {
    return [this, kind, reg_name, reg, mask](Time t, uint8_t asked) {
        if ((asked & mask) == reg) log_.event(t, kind, reg_name);
    };
}

void BoardWiring::wire_sensors() {
    for (const SensorWiring &s : cfg_.board.sensors) {
        std::function<void(Time, uint8_t)> on_read = [](Time, uint8_t) {};
        if (s.role == "gyro")
            on_read = data_read_event("gyro_read", "OUT_X_L", l3gd20::OUT_X_L, on_spi(s.bus) ? kSpiRegisterBits : kI2cRegisterBits);
        if (s.role == "accel") on_read = data_read_event("accel_read", "OUT_X_L_A", lsm303::OUT_X_L_A, kI2cRegisterBits);
        if (on_spi(s.bus)) {  // the L3GD20 (the loader allows no other chip on SPI)
            const BusWiring &w = *cfg_.board.bus(s.bus);
            const auto spi_read = [on_read](Time t, uint8_t command) {
                if (command & kSpiReadBit) on_read(t, command);
            };
            spi_probe_ = std::make_unique<SpiProbe>(sensors_.gyro(), spi_read, answers_of(s.role));
            chip_.attach_spi({bus_number(s.bus), spi_pin(w.sck), spi_pin(w.miso), spi_pin(w.mosi), static_cast<unsigned>(s.cs.port), s.cs.pin},
                             *spi_probe_);
        } else {
            const BusWiring *w = cfg_.board.bus(s.bus);
            Stm32f0I2c &block = i2c_block(s.bus);
            i2c_probes_.push_back(std::make_unique<I2cProbe>(
                static_cast<uint8_t>(s.address), sensors_.chip(s.role), on_read, answers_of(s.role),
                [&block] { return block.scl_period(); }, [this, w] { return routed(w->scl) && routed(w->sda); }, log_));
            i2c_bus(s.bus).attach(static_cast<uint8_t>(s.address), i2c_probes_.back().get());
        }
        if (!s.data_ready.wired()) continue;
        const BoardPin p = s.data_ready;
        const auto drive = [this, p](Time t, bool level) { chip_.gpio[p.port]->drive(p.pin, level, t); };
        if (s.role == "gyro") sensors_.gyro().attach_drdy(sched_, drive);
        else if (s.role == "accel") sensors_.accel().attach_int1(sched_, drive);
    }
    wire_i2c_lines();
}

// A disturbance hits the address or byte whose time on the lines overlaps the window;
// installed only for a case with a fault on the bus's lines: the controller asks at every byte.
void BoardWiring::wire_i2c_lines() {
    for (const BusWiring &w : cfg_.board.buses) {
        if (!on_i2c(w.bus)) continue;
        const std::string bus = w.bus;
        I2cBus &lines = i2c_bus(bus);
        lines.sda_low_until = [this, bus](Time t) {
            I2cLines l(t);
            faults_.apply(bus, t, l);
            return std::max(l.sda_held_until, l.held_until);
        };
        if (faults_.has(bus, "i2c_bus_held"))  // the controller asks at every ISR read
            lines.foreign_start = [this, bus](Time t) {
                I2cLines l(t);
                faults_.apply(bus, t, l);
                return l.foreign_start;
            };
        if (faults_.acts_on_lines(bus))
            lines.disturbance = [this, bus](Time from, Time to) { return faults_.transfer_fault(bus, from, to); };
    }
}

void BoardWiring::wire_analog() {
    if (cfg_.board.analog.empty()) return;
    chip_.analog_in = [this](unsigned port, unsigned pin, Time t) {
        for (const AnalogInput &a : cfg_.board.analog) {
            if (a.pin.port != static_cast<int>(port) || a.pin.pin != pin) continue;
            if (a.source == AnalogInput::Source::fixed) return a.volts;
            if (a.source != AnalogInput::Source::battery) break;
            plant_.advance_to(t);
            return a.gain * battery_voltage_V(cfg_.rig, plant_.plant().state());
        }
        return std::nan("");
    };
}

void BoardWiring::wire_escs() {
    std::vector<Stm32f0Tim *> hooked;
    for (const EscWiring &e : cfg_.board.escs)
        escs_.push_back({&e, chip_.timer(e.timer), std::to_string(e.motor), std::make_unique<EscInput>(e.protocol, cfg_.rig)});
    for (const Esc &esc : escs_) {
        Stm32f0Tim *tim = esc.timer;
        if (std::find(hooked.begin(), hooked.end(), tim) != hooked.end()) continue;
        hooked.push_back(tim);
        const std::string name = tim->name();
        // A DShot timer's CCRs are written by its DMA at every bit: its frames are the events.
        const bool dshot = std::any_of(escs_.begin(), escs_.end(), [tim](const Esc &x) { return x.timer == tim && x.input->dshot(); });
        if (dshot && !esc_hold_added_) {
            esc_hold_ = sched_.add([this](Time t) {
                plant_.advance_to(t);
                for (Esc &x : escs_) x.input->expire(t);
                apply_esc_inputs();
                hold_escs();
            });
            esc_hold_added_ = true;
        }
        tim->on_wave = [this, tim, dshot](Time t, unsigned ch, PwmWave w) {
            plant_.advance_to(t);
            if (log_.recording() && !dshot) {  // a CCR written in a loop changes the wave each time
                char b[96];
                std::snprintf(b, sizeof b, "ch%u high %.3f us period %.3f us", ch + 1, w.high_s * kMicrosecondsPerSecond,
                              w.period_s * kMicrosecondsPerSecond);
                log_.event(t, "pwm_wave", b);
            }
            for (Esc &x : escs_) {
                if (x.timer != tim || x.wiring->channel != ch + 1) continue;
                const PwmWave pin = routed(x.wiring->pin) ? w : PwmWave{};
                const std::optional<DshotFrame> f = x.input->on_wave(t, pin);
                if (f && !f->ok) log_.event(t, "esc_frame_error", "motor " + x.motor + " " + x.input->spec().name + ": " + f->error);
                else if (f && log_.recording()) log_.event(t, "esc_frame", dshot_frame_text(x.wiring->motor, x.input->spec(), *f));
                else if (!x.input->dshot() && x.input->spec().protocol != EscProtocol::pwm && log_.recording())
                    log_.event(t, "esc_command", analog_command_text(x.wiring->motor, x.input->spec(), pin, x.input->command()));
            }
            apply_esc_inputs();
            if (dshot) hold_escs();
        };
        if (dshot) continue;
        tim->on_compare_write = [this, name](Time t, unsigned ch) {
            if (log_.recording()) log_.event(t, "ccr_write", name + " CCR" + std::to_string(ch + 1));
        };
        tim->on_compare_load = [this, name](Time t) {
            if (log_.recording()) log_.event(t, "pwm_load", name + " update loaded CCR");
        };
    }
}

void BoardWiring::hold_escs() {
    Time until = kNever;
    for (const Esc &x : escs_) until = std::min(until, x.input->hold_until());
    if (until == kNever) sched_.cancel(esc_hold_);
    else sched_.at(esc_hold_, until + 1);
}

void BoardWiring::apply_esc_inputs() {
    for (const Esc &esc : escs_) {
        const EscWiring &e = *esc.wiring;
        EscPulse p{esc.input->plant_wave(routed(e.pin) ? esc.timer->wave(e.channel - 1) : PwmWave{}), cfg_.rig.esc_min_pulse_s};
        faults_.apply(esc.motor, plant_.now(), p);
        plant_.plant().set_esc_input(e.motor - 1, p.wave.high_s, p.wave.period_s);
    }
}

void BoardWiring::wire_link(std::function<void(Time, uint8_t)> link_tx, std::function<void(Time, uint8_t)> console_tx,
                            std::function<void(unsigned, Time, uint8_t)> port_tx) {
    link_usart_ = cfg_.board.link.usart ? chip_.usart(cfg_.board.link.usart) : nullptr;
    console_usart_ = cfg_.board.console.usart ? chip_.usart(cfg_.board.console.usart) : nullptr;
    if (link_usart_)
        link_usart_->on_transmit = [this, link_tx](Time t, uint8_t b) {
            // else the pin is not driven by the USART's TX; with SWAP (RM0091 27.8.2) it drives the RX pin
            if (routed(cfg_.board.link.tx) && !link_usart_->swapped()) link_tx(t, b);
            else if (link_usart_->swapped()) log_.event(t, "uart_tx_lost", cfg_.board.link.tx.name() + ": USART" + std::to_string(cfg_.board.link.usart) + " SWAP puts TX on the RX pin");
        };
    if (console_usart_ && console_usart_ != link_usart_)
        console_usart_->on_transmit = [this, console_tx](Time t, uint8_t b) {
            if (routed(cfg_.board.console.tx)) console_tx(t, b);
        };
    for (const SerialPort &p : cfg_.inputs.ports) {
        Stm32f0Usart *u = chip_.usart(p.usart);
        if (!u || u == link_usart_ || u == console_usart_) continue;
        const BoardPin tx = p.tx;
        const unsigned n = p.usart;
        u->on_transmit = [this, port_tx, tx, n](Time t, uint8_t b) {
            if (routed(tx)) port_tx(n, t, b);
        };
    }
}

void BoardWiring::link_rx(Time t, uint8_t byte, double sender_baud) {
    // SWAP or half-duplex (RM0091 27.8.2, 27.5.13): the receiver listens on the other pin, not the one the bench drives.
    if (link_usart_ && link_usart_->receives_on_tx_pin())
        log_.event(t, "uart_rx_lost", cfg_.board.link.rx.name() + ": USART" + std::to_string(cfg_.board.link.usart) + " receives on its TX pin (SWAP/HDSEL)");
    else if (link_usart_ && routed(cfg_.board.link.rx)) link_usart_->receive(t, byte, sender_baud);
    else log_.event(t, "uart_rx_lost", cfg_.board.link.rx.name() + " not routed to USART" + std::to_string(cfg_.board.link.usart) + "_RX");
}

}  // namespace hil
