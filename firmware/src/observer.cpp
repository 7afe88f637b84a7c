// SPDX-License-Identifier: MIT
// Disturbance observer: two second-order difference equations sharing Q's poles.
#include "observer.hpp"

#include <math.h>

namespace control {

QFilter design_q(float bandwidth_hz, float period_s) {
    const float p = expf(-2.0f * 3.14159265358979f * bandwidth_hz * period_s);
    const float aq1 = -2.0f * p, aq0 = p * p;
    return {1.0f + aq1 + aq0, aq1, aq0};
}

void DisturbanceObserver::configure(const RateModel &model, const QFilter &q) {
    m_ = model;
    q_ = q;
    reset();
}

void DisturbanceObserver::reset() {
    yd_[0] = yd_[1] = w_[0] = w_[1] = ua_[0] = ua_[1] = v_[0] = v_[1] = 0.0f;
    dhat_ = 0.0f;
}

float DisturbanceObserver::step(float yd, float u, float u_limit) {
    // w = Q Ghat^-1 yd = (bq0/b0) (z^2 + a1 z + a0) / (z^2 + aq1 z + aq0) yd
    const float w = -q_.aq1 * w_[0] - q_.aq0 * w_[1] + (q_.bq0 / m_.b0) * (yd + m_.a1 * yd_[0] + m_.a0 * yd_[1]);
    // v = Q u_applied = bq0 / (z^2 + aq1 z + aq0) u_applied (two periods of delay)
    const float v = -q_.aq1 * v_[0] - q_.aq0 * v_[1] + q_.bq0 * ua_[1];
    dhat_ = w - v;
    float ua = u - dhat_;
    if (!(ua == ua)) ua = 0.0f;  // NaN guard
    if (ua > u_limit) ua = u_limit;
    if (ua < -u_limit) ua = -u_limit;
    yd_[1] = yd_[0]; yd_[0] = yd;
    w_[1] = w_[0]; w_[0] = w;
    v_[1] = v_[0]; v_[0] = v;
    ua_[1] = ua_[0]; ua_[0] = ua;
    return ua;
}

}  // namespace control
