// SPDX-License-Identifier: MIT
// Least squares with Eigen: one row per control period, parameter covariance
// sigma^2 (Phi^T Phi)^-1, and the simulated fit of Fig. 1.
#include "identify.hpp"

#include "control_period.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "case_file.hpp"

namespace hil {

namespace {
constexpr double kPeriod = control_period::kPeriodSeconds;  // T, the firmware's control period
constexpr double kPrefilterHz = 10.0;   // the paper's zero-phase pre-filter

struct PeriodSample {
    double u, yd;
};

// One sample per firmware period: the trace row where fw_loop first shows it.
std::vector<PeriodSample> read_periods(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": missing; identify needs a recorded bundle");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream hs(line);
    for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
    const auto col = [&](const char *n) {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == n) return i;
        throw InputError(path + ": no column " + n);
    };
    const size_t cu = col("fw_command"), cy = col("fw_rate_rad_s"), cl = col("fw_loop"), cm = col("fw_mode");
    std::vector<PeriodSample> out;
    double last_loop = -1;
    while (std::getline(in, line)) {
        std::vector<double> v;
        std::stringstream ss(line);
        for (std::string x; std::getline(ss, x, ',');) v.push_back(std::strtod(x.c_str(), nullptr));
        if (v.size() != names.size() || v[cl] == last_loop) continue;
        last_loop = v[cl];
        if (v[cm] != 3) continue;  // hlink::Mode::Identify
        out.push_back({v[cu], v[cy]});
    }
    return out;
}
// Zero-phase low-pass: a second-order Butterworth run forwards then backwards
// (the paper pre-filters at 10 Hz, a tenth of Nyquist). Applied to u and yd alike,
// it leaves the input-output relation the model describes unchanged.
std::vector<double> zero_phase_lowpass(const std::vector<double> &x, double cutoff_hz, double fs_hz) {
    const double k = std::tan(M_PI * cutoff_hz / fs_hz), norm = 1.0 / (1.0 + std::sqrt(2.0) * k + k * k);
    const double b0 = k * k * norm, b1 = 2.0 * b0, b2 = b0;
    const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - std::sqrt(2.0) * k + k * k) * norm;
    const auto pass = [&](std::vector<double> v) {
        double x1 = v.empty() ? 0 : v[0], x2 = x1, y1 = x1, y2 = x1;  // start settled on the first value
        for (double &e : v) {
            const double y = b0 * e + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            x2 = x1; x1 = e; y2 = y1; y1 = y;
            e = y;
        }
        return v;
    };
    std::vector<double> f = pass(x);
    std::reverse(f.begin(), f.end());
    f = pass(f);
    std::reverse(f.begin(), f.end());
    return f;
}

}  // namespace

LinearModelParams model_from_rig(const RigParams &rig, double T) {
    const double b = rig.hinge_viscous_N_m_s / rig.inertia_kg_m2;
    const double bv = 1.0 / rig.motor_time_constant_s;
    const double ikv = bv * 2.0 * rig.arm_length_m * rig.thrust_full_N / rig.inertia_kg_m2;
    return {ikv * T * T, T * (b + bv) - 2.0, 1.0 - T * (b + bv) + b * bv * T * T, T};
}

namespace {

// A run's per-period samples after the pre-filter, and where the excitation starts.
struct Excited {
    std::vector<PeriodSample> s;
    size_t first = 0;
};

Excited excited_periods(const std::string &dir) {
    Excited e;
    e.s = read_periods(dir + "/trace.csv");
    auto &s = e.s;
    std::vector<double> u, yd;
    for (const auto &p : s) { u.push_back(p.u); yd.push_back(p.yd); }
    // The first nonzero u is found on the raw input; the filtered one spreads backwards.
    size_t k = 0;
    while (k < s.size() && s[k].u == 0.0) ++k;
    const std::vector<double> uf = zero_phase_lowpass(u, kPrefilterHz, 1.0 / kPeriod), yf = zero_phase_lowpass(yd, kPrefilterHz, 1.0 / kPeriod);
    for (size_t i = 0; i < s.size(); ++i) s[i] = {i < k ? 0.0 : uf[i], yf[i]};
    // Start where the excitation starts; keep everything after it (the free response too).
    while (e.first < s.size() && s[e.first].u == 0.0) ++e.first;
    if (s.size() < e.first + 50) throw InputError(dir + ": fewer than 50 excited periods in identify mode; nothing to fit");
    return e;
}

// The model driven by u alone from the measured initial conditions: 100 (1 - |y - ys| / |y - mean y|).
double simulated_fit(const Excited &e, const LinearModelParams &m, std::vector<double> *predicted = nullptr) {
    const auto &s = e.s;
    const size_t first = e.first;
    double mean = 0;
    for (size_t k = first; k < s.size(); ++k) mean += s[k].yd / static_cast<double>(s.size() - first);
    std::vector<double> ys(s.size() - first, 0.0);
    ys[0] = s[first].yd;
    ys[1] = s[first + 1].yd;
    double err = 0, dev = 0;
    for (size_t k = 2; k < ys.size(); ++k) {
        ys[k] = -m.a1 * ys[k - 1] - m.a0 * ys[k - 2] + m.b0 * s[first + k - 2].u;
        err += (s[first + k].yd - ys[k]) * (s[first + k].yd - ys[k]);
        dev += (s[first + k].yd - mean) * (s[first + k].yd - mean);
    }
    if (predicted) *predicted = ys;
    return 100.0 * (1.0 - std::sqrt(err) / std::sqrt(dev));
}

}  // namespace

double validation_fit_pct(const std::string &bundle_dir, const LinearModelParams &model) {
    return simulated_fit(excited_periods(bundle_dir), model);
}

Identified identify_bundle(const std::string &dir) {
    const Excited e = excited_periods(dir);
    const auto &s = e.s;
    const size_t first = e.first;
    const size_t n = s.size() - first - 2;
    Eigen::MatrixXd phi(n, 3);
    Eigen::VectorXd y(n);
    for (size_t i = 0; i < n; ++i) {
        const size_t k = first + 2 + i;
        phi(i, 0) = -s[k - 1].yd;
        phi(i, 1) = -s[k - 2].yd;
        phi(i, 2) = s[k - 2].u;
        y(i) = s[k].yd;
    }
    const Eigen::Vector3d theta = phi.colPivHouseholderQr().solve(y);
    const Eigen::VectorXd resid = y - phi * theta;
    const double sigma2 = resid.squaredNorm() / static_cast<double>(n - 3);
    const Eigen::Matrix3d cov = sigma2 * (phi.transpose() * phi).inverse();
    Identified id;
    id.model = {theta(2), theta(0), theta(1), kPeriod};
    id.std_a1 = std::sqrt(cov(0, 0));
    id.std_a0 = std::sqrt(cov(1, 1));
    id.std_b0 = std::sqrt(cov(2, 2));
    const double mean = y.mean();
    const double sst = (y.array() - mean).square().sum();
    id.r2_one_step = 1.0 - resid.squaredNorm() / sst;
    id.fit_simulated_pct = simulated_fit(e, id.model, &id.predicted_yd);
    for (size_t k = first; k < s.size(); ++k) {
        id.t_s.push_back(static_cast<double>(k) * kPeriod);
        id.measured_yd.push_back(s[k].yd);
        id.u.push_back(s[k].u);
    }
    id.samples = n;
    return id;
}

}  // namespace hil
