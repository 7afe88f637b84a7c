// SPDX-License-Identifier: MIT
// A sensor chip's error model, applied to what it physically experiences (SensorTruth,
// hil/sensor_signals.hpp).
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>

#include "hil/periph.hpp"

namespace hil {

// Per-axis error model, applied in physical units before quantisation.
struct AxisErrorModel {
    double bias = 0;            // in the sensor's physical unit (dps, g, gauss)
    double scale_error = 0;     // fraction, e.g. 0.01 = +1 %
    double noise_density = 0;   // unit/sqrt(Hz); white noise over the output bandwidth
    double cross_axis = 0;      // fraction of each other axis's input this axis also reads, e.g. 0.02 = 2 %
};

// The input an axis senses: its own, plus cross_axis times each of the other two (a
// misaligned or coupled sense element). Neither datasheet gives a figure; zero by default.
inline double cross_coupled(const double (&v)[3], int axis, const AxisErrorModel &e) {
    return v[axis] + e.cross_axis * (v[(axis + 1) % 3] + v[(axis + 2) % 3]);
}

// Deterministic Gaussian noise: a pure function of (seed, stream, index), so a
// sample's noise does not depend on when or how often the firmware reads.
inline uint64_t splitmix64(uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}
inline double gaussian(uint64_t seed, uint64_t stream, uint64_t index) {
    const uint64_t a = splitmix64(seed ^ splitmix64(stream * 0x100000001B3ull ^ splitmix64(index)));
    const uint64_t b = splitmix64(a);
    const double u1 = (static_cast<double>(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

inline double apply_errors(double truth, const AxisErrorModel &e, double bandwidth_hz, uint64_t seed,
                           uint64_t stream, uint64_t index) {
    const double sigma = e.noise_density * std::sqrt(bandwidth_hz);
    return truth * (1.0 + e.scale_error) + e.bias + sigma * gaussian(seed, stream, index);
}

inline int16_t saturate16(double counts) {
    const double r = std::nearbyint(counts);
    return static_cast<int16_t>(r > 32767.0 ? 32767.0 : (r < -32768.0 ? -32768.0 : r));
}

}  // namespace hil
