// SPDX-License-Identifier: MIT
// The bench as signal generator and serial terminal: the case's pin inputs driven onto the
// GPIO pins edge by edge at their virtual times (so EXTI and the timers' inputs see them),
// and the case's bytes into USART RX pins, at times or in reply to what the USART's TX sent
// (an expect/send list), and I2C transactions as the master of a bus towards the chip's I2C
// in slave mode. Each action is one `input` event.
#pragma once
#include <array>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hil/i2c_bench_master.hpp"
#include "hil/run_config.hpp"
#include "hil/stm32f072.hpp"

namespace hil {

class InputDriver {
public:
    InputDriver(const RunInputs &inputs, Stm32f072 &chip, EventSink &log);
    InputDriver(const InputDriver &) = delete;  // the chip's TX hooks point back here
    InputDriver &operator=(const InputDriver &) = delete;

    // Logs every pin action, schedules the first edge of each and each port's messages (each
    // logged when it goes on the wire), and taps the TX of each USART with an expect list
    // (after the board's own hooks are set: they are kept and called first).
    void start(Scheduler &sched);
    void stop(Scheduler &sched);
    // A reset of the MCU released every pin the bench drives: drive them again as they were
    // (at power-on: a button's inactive level).
    void after_reset(Time t);

    // Levels held now, by port and pin (-1: not driven), for tests.
    int held(unsigned port, unsigned pin) const { return held_[port][pin]; }

private:
    struct PinRun {
        const PinInput *in;
        uint64_t next = 0, edges = 0;
        Scheduler::Id id = 0;
    };
    struct Message {
        Time at;
        const std::vector<uint8_t> *bytes;
        const std::string *what;
    };
    struct Line {
        const SerialPort *port;
        std::deque<Message> pending;                 // in time order: sent when due and the line is free
        std::deque<std::pair<Time, uint8_t>> queue;  // the message on the wire: each byte's arrival (its stop bit's end)
        Time free = 0;                               // when the line is idle again
        Time frame_ns = 0;
        Scheduler::Id id = 0;
        std::vector<const SerialExpect *> steps;
        size_t step = 0;
        std::string seen;  // the TX's last bytes, as long as the step's pattern
    };
    void edge(PinRun &run, Time t);
    void drive(const BoardPin &p, int level, Time t);
    void post(Line &line, const Message &m);
    void service(Line &line, Time t);
    void tx_byte(Line &line, Time t, uint8_t b);

    const RunInputs &inputs_;
    Stm32f072 &chip_;
    EventSink &log_;
    Scheduler *sched_ = nullptr;
    std::vector<PinRun> pins_;
    std::deque<Line> lines_;  // stable addresses: the TX hooks hold them
    // The bench as master of I2C1 and I2C2 (index bus - 1), made for a case that uses them.
    std::array<std::unique_ptr<I2cBenchMaster>, 2> i2c_masters_;
    std::array<std::array<int, 16>, 6> held_;
};

}  // namespace hil
