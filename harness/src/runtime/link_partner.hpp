// SPDX-License-Identifier: MIT
// The bench's side of the link: the case's messages (set-points, mode, parameters, arm) as
// bytes on the firmware's RX pin, each one frame time after the previous at the bench's
// baud, through the link faults (delay, loss, corruption, a transmitter off its baud).
#pragma once
#include <deque>
#include <functional>
#include <utility>
#include <vector>

#include "fault_injector.hpp"
#include "hil/run_config.hpp"

namespace hil {

class LinkPartner {
public:
    // Lays the messages out on the line and logs each one's link_tx event at the time its
    // first byte goes out: a message that is due while the previous one is still on the
    // wire waits for it.
    LinkPartner(const std::vector<TimedBytes> &messages, double baud, const FaultInjector &faults, EventSink &log);
    // Delivers each byte at its time (its stop bit's end) to rx_pin (the board's RX pin), with
    // the baud it was sent at; scheduled on sched.
    using RxPin = std::function<void(Time, uint8_t, double baud)>;
    void start(Scheduler &sched, RxPin rx_pin);
    void stop(Scheduler &sched) { sched.cancel(deliver_event_); }

    // The bytes still to be delivered, with their arrival times.
    const std::deque<std::pair<Time, uint8_t>> &queued() const { return queue_; }

private:
    static constexpr double kBitsPerFrame = 10;  // start bit, 8 data bits, stop bit
    void deliver(Time t);

    const FaultInjector &faults_;
    std::deque<std::pair<Time, uint8_t>> queue_;
    Scheduler *sched_ = nullptr;
    Scheduler::Id deliver_event_ = 0;
    RxPin rx_pin_;
    double baud_;
};

}  // namespace hil
