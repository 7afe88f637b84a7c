// SPDX-License-Identifier: MIT
// Disturbance observer of Fig. 2 (paper eqs. 7-8, controller.md E4): pure C++,
// compiles for the host. dhat = Q Ghat^-1 yd - Q u_applied; u_applied = u - dhat.
#pragma once

namespace control {

// The rate model Ghat(z) = b0 / (z^2 + a1 z + a0) from u to yd [rad/s], T = 5 ms.
struct RateModel {
    float b0 = 0.0231f;   // paper (7)
    float a1 = -1.9776f;
    float a0 = 0.9778f;
};

// Q(z) = bq0 / (z^2 + aq1 z + aq0) with a double real pole at exp(-2 pi fQ T):
// unity DC gain (bq0 = 1 + aq1 + aq0), relative degree 2, so Q Ghat^-1 is biproper
// (erratum E4: the printed (8) has no finite DC gain).
struct QFilter {
    float bq0, aq1, aq0;
};
QFilter design_q(float bandwidth_hz, float period_s);

class DisturbanceObserver {
public:
    void configure(const RateModel &model, const QFilter &q);
    void reset();
    // One period: the gyro rate yd [rad/s] measured now and the command u the outer
    // law asks for; returns u_applied = u - dhat, limited to +-u_limit, which is also
    // what the observer takes as applied (the mixer cannot apply more).
    float step(float yd_rad_s, float u, float u_limit);
    float estimate() const { return dhat_; }

private:
    RateModel m_{};
    QFilter q_{1.0f, 0.0f, 0.0f};
    float yd_[2] = {0, 0};   // yd(k-1), yd(k-2)
    float w_[2] = {0, 0};    // Q Ghat^-1 yd, past outputs
    float ua_[2] = {0, 0};   // u_applied(k-1), u_applied(k-2)
    float v_[2] = {0, 0};    // Q u_applied, past outputs
    float dhat_ = 0;
};

}  // namespace control
