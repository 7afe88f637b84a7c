// SPDX-License-Identifier: MIT
// The bench's side of the link (link_partner.hpp).
#include "link_partner.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace hil {

namespace {
constexpr std::string_view kRx = "rx";  // the link faults' target: the bytes the bench sends
}  // namespace

LinkPartner::LinkPartner(const std::vector<TimedBytes> &messages, double baud, const FaultInjector &faults, EventSink &log)
    : faults_(faults), baud_(baud) {
    std::vector<TimedBytes> sorted = messages;
    for (TimedBytes &m : sorted) {  // a delayed link holds what is sent in its window back
        LinkByte b;
        faults_.apply(kRx, m.t_ns, b);
        m.t_ns += b.delay_ns;
    }
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto &a, const auto &b) { return a.t_ns < b.t_ns; });
    Time line_free = 0;
    for (const TimedBytes &m : sorted) {
        Time t = std::max(m.t_ns, line_free);
        log.event(t, "link_tx", m.what);
        LinkByte b;  // a transmitter off its baud sends the whole message at its own rate
        faults_.apply(kRx, t, b);
        const Time frame_ns = static_cast<Time>(std::llround(kBitsPerFrame * 1e9 / (baud * b.baud_factor)));
        for (uint8_t byte : m.bytes) queue_.emplace_back(t += frame_ns, byte);
        line_free = t;
    }
}

void LinkPartner::start(Scheduler &sched, RxPin rx_pin) {
    sched_ = &sched;
    rx_pin_ = std::move(rx_pin);
    deliver_event_ = sched.add([this](Time t) { deliver(t); });
    if (!queue_.empty()) sched.at(deliver_event_, queue_.front().first);
}

void LinkPartner::deliver(Time t) {
    while (!queue_.empty() && queue_.front().first <= t) {
        const auto [when, value] = queue_.front();
        queue_.pop_front();
        LinkByte b;
        b.value = value;
        faults_.apply(kRx, when, b);
        if (b.arrives) rx_pin_(when, b.value, baud_ * b.baud_factor);  // a cut cable: the byte never arrives
    }
    if (!queue_.empty()) sched_->at(deliver_event_, queue_.front().first);
}

}  // namespace hil
