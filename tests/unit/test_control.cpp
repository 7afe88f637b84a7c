// SPDX-License-Identifier: MIT
// The firmware's control code on the host: Gamma(e) as (10), the observer
// recovering a constant input disturbance on model (7), Q with unity DC gain.
#include <gtest/gtest.h>

#include <cmath>

#include "control.hpp"
#include "observer.hpp"

using namespace control;

TEST(Control, GammaMatchesEquation10) {
    for (float e : {0.0f, 0.3f, 0.785f, 1.0f, -1.2f}) {
        const float want = 1.0f - 1.0f / (1.0f + std::exp(35.0f * (0.785398f - std::fabs(e))));
        EXPECT_NEAR(cnf_gamma(e, 35.0f, 0.785398f), want, 1e-6f) << "e = " << e;
    }
    EXPECT_NEAR(cnf_gamma(0.785398f, 35.0f, 0.785398f), 0.5f, 1e-6f);
}

TEST(Control, ErrorSignIsReferenceMinusEstimate) {
    Params p;
    // Below the reference (e > 0) with no rate, the command must push towards it (E5).
    EXPECT_GT(control_law(hlink::Mode::CNF, p, 0.5f, 0.0f), 0.0f);
    EXPECT_GT(control_law(hlink::Mode::PD, p, 0.5f, 0.0f), 0.0f);
}

TEST(Observer, QHasUnityDcGain) {
    const QFilter q = design_q(20.0f, 0.005f);
    EXPECT_NEAR(q.bq0 / (1.0f + q.aq1 + q.aq0), 1.0f, 1e-6f);
}

TEST(Observer, RecoversConstantInputDisturbanceOnModel7) {
    const RateModel m;  // paper (7)
    DisturbanceObserver dob;
    dob.configure(m, design_q(20.0f, 0.005f));
    const float d = 0.05f;
    float yd[3] = {0, 0, 0}, ua[3] = {0, 0, 0};
    int settled_at = -1;
    for (int k = 0; k < 400; ++k) {
        // Plant: yd(k) = -a1 yd(k-1) - a0 yd(k-2) + b0 (ua(k-2) + d)
        const float y = -m.a1 * yd[0] - m.a0 * yd[1] + m.b0 * (ua[1] + d);
        yd[1] = yd[0];
        yd[0] = y;
        const float applied = dob.step(y, 0.0f, 1.0f);
        ua[1] = ua[0];
        ua[0] = applied;
        if (settled_at < 0 && std::fabs(dob.estimate() - d) < 0.02f * d) settled_at = k;
        if (settled_at >= 0) {
            EXPECT_NEAR(dob.estimate(), d, 0.05f * d) << "k = " << k;
        }
    }
    ASSERT_GE(settled_at, 0) << "dhat never came within 2 % of d";
    EXPECT_LT(settled_at, 100) << "more than 0.5 s to recover the disturbance";
}
