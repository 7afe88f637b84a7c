// SPDX-License-Identifier: MIT
// The bench as signal generator and serial terminal (input_driver.hpp).
#include "input_driver.hpp"

#include <algorithm>
#include <cmath>

#include "hil/input_schedule.hpp"

namespace hil {

namespace {
// A byte as the port's format puts it on the wire (8N1 unless an RC protocol sets another).
UartFrame frame_of(const SerialPort &p, uint8_t byte) {
    UartFrame f;
    f.data = byte;
    f.data_bits = p.data_bits;
    f.parity = p.parity == 1 ? UartFrame::Parity::even : p.parity == 2 ? UartFrame::Parity::odd : UartFrame::Parity::none;
    f.stop_bits = p.stop_bits;
    f.inverted = p.inverted;
    return f;
}
}  // namespace

InputDriver::InputDriver(const RunInputs &inputs, Stm32f072 &chip, EventSink &log) : inputs_(inputs), chip_(chip), log_(log) {
    for (auto &port : held_) port.fill(-1);
    // A pin whose first action is a press rests at the inactive level from power-on.
    for (const PinInput &in : inputs_.pins) {
        const BoardPin &p = in.pin;
        const bool first = std::none_of(inputs_.pins.begin(), inputs_.pins.end(), [&](const PinInput &o) {
            return o.pin.port == p.port && o.pin.pin == p.pin && o.start_ns < in.start_ns;
        });
        if (first && in.kind == PinInput::Kind::press) held_[p.port][p.pin] = 1 - in.level;
    }
    for (const SerialPort &p : inputs_.ports) {
        Line line;
        line.port = &p;
        line.frame_ns = static_cast<Time>(std::llround(frame_of(p, 0).bit_times() * 1e9 / p.baud));
        for (const SerialExpect &e : inputs_.expects)
            if (e.usart == p.usart) line.steps.push_back(&e);
        lines_.push_back(std::move(line));
    }
}

void InputDriver::start(Scheduler &sched) {
    sched_ = &sched;
    for (const PinInput &in : inputs_.pins) {
        log_.event(in.start_ns, "input", in.label);
        pins_.push_back({&in, 0, edge_count(in), 0});
    }
    for (PinRun &run : pins_) {
        run.id = sched.add([this, &run](Time t) { edge(run, t); });
        if (run.edges) sched.at(run.id, pin_edge(*run.in, 0).t_ns);
    }
    std::vector<const I2cMasterInput *> transactions;  // each bus's in time order (the case's order for a tie)
    for (const I2cMasterInput &m : inputs_.i2c_masters) transactions.push_back(&m);
    std::stable_sort(transactions.begin(), transactions.end(),
                     [](const I2cMasterInput *a, const I2cMasterInput *b) { return a->at_ns < b->at_ns; });
    for (const I2cMasterInput *mp : transactions) {
        const I2cMasterInput &m = *mp;
        auto &master = i2c_masters_[m.bus - 1];
        if (!master) {
            Stm32f0I2c &i2c = m.bus == 1 ? chip_.i2c1 : chip_.i2c2;
            const BoardPin scl = m.scl, sda = m.sda;
            master = std::make_unique<I2cBenchMaster>(m.bus == 1 ? "I2C1" : "I2C2", sched, log_, i2c, [this, scl, sda] {
                return chip_.gpio[scl.port]->routed(scl.pin, scl.af) && chip_.gpio[sda.port]->routed(sda.pin, sda.af);
            });
        }
        log_.event(m.at_ns, "input", m.what);
        I2cMasterTransfer t;
        t.address = m.address;
        t.ten_bit = m.ten_bit;
        t.write = m.write;
        t.read = m.read;
        t.bus_hz = m.bus_hz;
        t.stretch_timeout = m.stretch_timeout_ns;
        t.at = m.at_ns;
        master->submit(t);
    }
    for (Line &line : lines_) {
        line.id = sched.add([this, &line](Time t) { service(line, t); });
        for (const SerialSend &s : inputs_.sends)
            if (s.usart == line.port->usart) post(line, {s.at_ns, &s.bytes, &s.what});
        if (line.steps.empty()) continue;
        Stm32f0Usart *u = chip_.usart(line.port->usart);
        auto board_hook = u->on_transmit;
        const BoardPin tx = line.port->tx;
        u->on_transmit = [this, board_hook, tx, &line](Time t, uint8_t b) {
            if (board_hook) board_hook(t, b);
            if (chip_.gpio[tx.port]->routed(tx.pin, tx.af)) tx_byte(line, t, b);
        };
    }
}

void InputDriver::stop(Scheduler &sched) {
    for (const PinRun &run : pins_) sched.cancel(run.id);
    for (const Line &line : lines_) sched.cancel(line.id);
    for (auto &m : i2c_masters_)
        if (m) m->stop();
}

void InputDriver::after_reset(Time t) {
    for (unsigned port = 0; port < held_.size(); ++port)
        for (unsigned pin = 0; pin < 16; ++pin)
            if (held_[port][pin] >= 0) chip_.gpio[port]->drive(pin, held_[port][pin], t);
}

void InputDriver::drive(const BoardPin &p, int level, Time t) {
    held_[p.port][p.pin] = level;
    chip_.gpio[p.port]->drive(p.pin, level, t);
}

void InputDriver::edge(PinRun &run, Time) {
    // The edge at its own time (a callback served late does not move it).
    const PinEdge e = pin_edge(*run.in, run.next++);
    drive(run.in->pin, e.level, e.t_ns);
    if (run.next < run.edges) sched_->at(run.id, pin_edge(*run.in, run.next).t_ns);
}

// A message joins the line's list after those due no later than it (sends in case order).
void InputDriver::post(Line &line, const Message &m) {
    auto it = line.pending.begin();
    while (it != line.pending.end() && it->at <= m.at) ++it;
    line.pending.insert(it, m);
    if (line.queue.empty()) sched_->at(line.id, std::max(line.pending.front().at, line.free));
}

// Delivers the bytes due at t, then puts the next due message on the wire (one 8N1 frame
// after another, from when it is due or the line is free).
void InputDriver::service(Line &line, Time t) {
    const SerialPort &p = *line.port;
    while (!line.queue.empty() && line.queue.front().first <= t) {
        const auto [when, value] = line.queue.front();
        line.queue.pop_front();
        Stm32f0Usart *u = chip_.usart(p.usart);
        // SWAP or half-duplex (RM0091 27.8.2, 27.5.13): the receiver is not on the RX pin the bench drives.
        if (u->receives_on_tx_pin()) log_.event(when, "uart_rx_lost", p.rx.name() + ": USART" + std::to_string(p.usart) + " receives on its TX pin (SWAP/HDSEL)");
        else if (chip_.gpio[p.rx.port]->routed(p.rx.pin, p.rx.af)) u->receive_frame(when, frame_of(p, value), p.baud);
        else log_.event(when, "uart_rx_lost", p.rx.name() + " not routed to USART" + std::to_string(p.usart) + "_RX");
    }
    if (line.queue.empty() && !line.pending.empty() && std::max(line.pending.front().at, line.free) <= t) {
        const Message m = line.pending.front();
        line.pending.pop_front();
        Time at = std::max(m.at, line.free);
        if (!m.what->empty()) log_.event(at, "input", *m.what);  // an RC receiver's frames after its first: no event each
        for (uint8_t b : *m.bytes) line.queue.emplace_back(at += line.frame_ns, b);
        line.free = at;
    }
    if (!line.queue.empty()) sched_->at(line.id, line.queue.front().first);
    else if (!line.pending.empty()) sched_->at(line.id, std::max(line.pending.front().at, line.free));
}

void InputDriver::tx_byte(Line &line, Time t, uint8_t b) {
    if (line.step >= line.steps.size()) return;
    const SerialExpect &step = *line.steps[line.step];
    line.seen += static_cast<char>(b);
    if (line.seen.size() > step.expect.size()) line.seen.erase(0, line.seen.size() - step.expect.size());
    if (line.seen != step.expect) return;
    line.seen.clear();
    ++line.step;
    post(line, {t + step.delay_ns, &step.send, &step.what});
}

}  // namespace hil
