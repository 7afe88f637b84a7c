// SPDX-License-Identifier: MIT
// The edges of a pin input (input_schedule.hpp).
#include "hil/input_schedule.hpp"

#include <cmath>

namespace hil {

namespace {
constexpr double kNsPerSecond = 1e9;

int64_t span_ns(const PinInput &in) { return in.stop_ns - in.start_ns; }

// The square or PWM cycles whose rising edge comes before stop_ns.
uint64_t cycles(const PinInput &in) {
    const double estimate = std::ceil(static_cast<double>(span_ns(in)) * in.freq_hz / kNsPerSecond);
    uint64_t n = estimate > 0 ? static_cast<uint64_t>(estimate) : 0;
    // The estimate's rounding, settled against the edges' own times.
    while (n > 0 && cycle_start_ns(in, n - 1) >= in.stop_ns) --n;
    while (cycle_start_ns(in, n) < in.stop_ns) ++n;
    return n;
}

// A sweep's edges whose phase is reached before stop_ns.
uint64_t sweep_edges(const PinInput &in) {
    const double half_cycles = (in.freq_hz + in.to_hz) * static_cast<double>(span_ns(in)) / kNsPerSecond;  // 2 x the phase at stop
    const double estimate = std::ceil(half_cycles);
    uint64_t j = estimate > 0 ? static_cast<uint64_t>(estimate) : 0;
    while (j > 0 && sweep_edge_ns(in, j - 1) >= in.stop_ns) --j;
    while (sweep_edge_ns(in, j) < in.stop_ns) ++j;
    return j;
}
}  // namespace

int64_t cycle_start_ns(const PinInput &in, uint64_t n) {
    return in.start_ns + std::llround(static_cast<double>(n) * kNsPerSecond / in.freq_hz);
}

int64_t sweep_edge_ns(const PinInput &in, uint64_t j) {
    // phase(t) = f0 t + a t^2 / 2 with a = (f1 - f0) / T; phase = c at t = 2c / (f0 + sqrt(f0^2 + 2 a c)),
    // the root without the cancellation of (-f0 + sqrt(...)) / a (and right for a = 0).
    const double span_s = static_cast<double>(span_ns(in)) / kNsPerSecond;
    const double a = (in.to_hz - in.freq_hz) / span_s;
    const double c = static_cast<double>(j) / 2;
    const double t_s = 2 * c / (in.freq_hz + std::sqrt(in.freq_hz * in.freq_hz + 2 * a * c));
    return in.start_ns + std::llround(t_s * kNsPerSecond);
}

uint64_t edge_count(const PinInput &in) {
    switch (in.kind) {
    case PinInput::Kind::level: return 1;
    case PinInput::Kind::press: return 2;
    case PinInput::Kind::square:
    case PinInput::Kind::pwm: return 2 * cycles(in);
    case PinInput::Kind::pulses: return 2 * in.count;
    case PinInput::Kind::sweep: {
        const uint64_t j = sweep_edges(in);
        return j + (j % 2);  // a last high half-cycle ends at stop_ns
    }
    case PinInput::Kind::train: return in.edges_ns.size();
    }
    return 0;
}

PinEdge pin_edge(const PinInput &in, uint64_t k) {
    switch (in.kind) {
    case PinInput::Kind::level: return {in.start_ns, in.level};
    case PinInput::Kind::press: return k == 0 ? PinEdge{in.start_ns, in.level} : PinEdge{in.stop_ns, 1 - in.level};
    case PinInput::Kind::square:
    case PinInput::Kind::pwm: {
        const uint64_t n = k / 2;
        if (k % 2 == 0) return {cycle_start_ns(in, n), 1};
        const int64_t fall = in.start_ns + std::llround((static_cast<double>(n) + in.duty) * kNsPerSecond / in.freq_hz);
        return {fall < in.stop_ns ? fall : in.stop_ns, 0};
    }
    case PinInput::Kind::pulses: {
        const int64_t rise = in.start_ns + static_cast<int64_t>(k / 2) * in.period_ns;
        return k % 2 == 0 ? PinEdge{rise, 1} : PinEdge{rise + in.width_ns, 0};
    }
    case PinInput::Kind::sweep: {
        const int64_t t = sweep_edge_ns(in, k);
        return {t < in.stop_ns ? t : in.stop_ns, k % 2 == 0 ? 1 : 0};
    }
    case PinInput::Kind::train: return {in.edges_ns[k], k % 2 == 0 ? 1 : 0};
    }
    return {in.start_ns, in.level};
}

}  // namespace hil
