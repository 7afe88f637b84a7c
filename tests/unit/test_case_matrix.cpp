// SPDX-License-Identifier: MIT
// Case matrices (issue 20 item 2): the draws' PRNG against SplitMix64's published output,
// the product's order, instances as the case parser reads them, nominal values for relative
// axes, errors naming the matrix's line; nearest-rank percentiles on hand-worked numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "campaign_stats.hpp"
#include "case_file.hpp"
#include "case_matrix.hpp"
#include "input_error.hpp"

using namespace hil;

namespace {

const char *kPath = "/tmp/hil_unit_matrix.yaml";

const std::string kCase =
    "name: m\n"
    "duration_s: 10\n"
    "sensors: {gyro_bias_dps: [0.5, -0.3, 0.2]}\n"
    "faults:\n"
    "  - {type: device_absent, target: gyro, start_s: 7.0, end_s: 7.5}\n";

struct Expanded {
    CaseMatrix m;
    std::vector<MatrixInstance> inst;
    std::vector<Case> cases;
};

Expanded expand(const std::string &matrix) {
    const std::string text = kCase + matrix;
    const Reader r(kPath);
    const YAML::Node root = load_yaml(r, text);
    Expanded e;
    e.m = read_matrix(r, root);
    const Case base = parse_case(matrix_base_yaml(root), kPath, rigs());
    for (size_t k = 0; k < e.m.instances; ++k) {
        e.inst.push_back(matrix_instance(r, root, e.m, k, base));
        e.cases.push_back(parse_case(e.inst.back().yaml, kPath, rigs()));
    }
    return e;
}

}  // namespace

TEST(CaseMatrix, DrawsHashIsSplitMix64) {
    // The first outputs of SplitMix64 from state 0 (the reference implementation, splitmix64.c):
    // next() adds the golden gamma and mixes, so output i is splitmix64(i * gamma).
    EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
    EXPECT_EQ(splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
    EXPECT_EQ(splitmix64(2 * 0x9E3779B97F4A7C15ull), 0x06C45D188009454Full);
}

TEST(CaseMatrix, ProductVariesTheLastAxisFastest) {
    const Expanded e = expand(
        "matrix:\n"
        "  vary:\n"
        "    params.kp: {values: [0.1, 0.2]}\n"
        "    faults[0].start_s: {values: [6, 7, 7.2]}\n");
    ASSERT_EQ(e.m.instances, 6u);
    EXPECT_EQ(e.cases[0].name, "m@0");
    EXPECT_EQ(e.cases[5].name, "m@5");
    EXPECT_DOUBLE_EQ(e.cases[1].params.at("kp"), 0.1);
    EXPECT_DOUBLE_EQ(e.cases[1].faults[0].start_s, 7);
    EXPECT_DOUBLE_EQ(e.cases[3].params.at("kp"), 0.2);
    EXPECT_DOUBLE_EQ(e.cases[3].faults[0].start_s, 6);
    EXPECT_DOUBLE_EQ(e.cases[3].faults[0].end_s, 7.5);  // not varied: as written
}

TEST(CaseMatrix, DrawsAreInRangeReproducibleAndWidthsSetTheEnd) {
    const std::string matrix =
        "matrix:\n"
        "  draws: 200\n"
        "  seed: 3\n"
        "  vary:\n"
        "    faults[0].start_s: {uniform: [2, 3]}\n"
        "    faults[0].width_s: {uniform: [0.1, 0.2]}\n"
        "    rig.mass_kg: {uniform: [0.9, 1.1], relative: true}\n"
        "    sensors.gyro_bias_dps[2]: {normal: [0, 5], clip: [-10, 10]}\n"
        "    seed: {integers: [1, 4]}\n";
    const Expanded a = expand(matrix), b = expand(matrix);
    double sum = 0, sum2 = 0;
    for (size_t k = 0; k < a.cases.size(); ++k) {
        const Case &c = a.cases[k];
        EXPECT_EQ(a.inst[k].yaml, b.inst[k].yaml);
        EXPECT_GE(c.faults[0].start_s, 2);
        EXPECT_LT(c.faults[0].start_s, 3);
        EXPECT_GE(c.faults[0].end_s - c.faults[0].start_s, 0.1 - 1e-9);
        EXPECT_LT(c.faults[0].end_s - c.faults[0].start_s, 0.2 + 1e-9);
        EXPECT_GE(c.rig.mass_kg, 0.9 * 1.2 - 1e-9);  // paper-450's 1.2 kg
        EXPECT_LE(c.rig.mass_kg, 1.1 * 1.2 + 1e-9);
        EXPECT_GE(c.seed, 1u);
        EXPECT_LE(c.seed, 4u);
        EXPECT_DOUBLE_EQ(c.gyro.axis[0].bias, 0.5);  // the other axes as written
        const double z = c.gyro.axis[2].bias;
        EXPECT_LE(std::fabs(z), 10);
        sum += z, sum2 += z * z;
    }
    const double n = static_cast<double>(a.cases.size()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(mean, 0, 1.0);  // 200 draws of N(0, 5): the mean within 2.8 standard errors
    EXPECT_NEAR(sd, 5, 0.8);
    EXPECT_NE(a.inst[0].yaml, expand("matrix:\n  draws: 200\n  seed: 4\n  vary:\n    faults[0].start_s: {uniform: [2, 3]}\n").inst[0].yaml);
}

TEST(CaseMatrix, BadMatricesNameTheirLine) {
    const auto err = [](const std::string &m) { return error_of([&] { expand(m); }); };
    {
        const std::string e = err("matrix:\n  draws: 2\n  vary:\n    rig.mas_kg: {uniform: [1, 2]}\n");
        EXPECT_NE(e.find(":9: matrix path 'rig.mas_kg': unknown rig parameter 'mas_kg'"), std::string::npos) << e;
    }
    {
        const std::string e = err("matrix:\n  draws: 2\n  vary:\n    faults[1].start_s: {uniform: [1, 2]}\n");
        EXPECT_NE(e.find(":9: matrix path 'faults[1].start_s': the case's 'faults' has 1 entries, no [1]"), std::string::npos) << e;
    }
    {
        const std::string e = err("matrix:\n  draws: 2\n  vary:\n    seed: {uniform: [2, 1]}\n");
        EXPECT_NE(e.find(":9: uniform [low, high] needs low < high"), std::string::npos) << e;
    }
    {
        const std::string e = err("matrix:\n  vary:\n    seed: {uniform: [1, 2]}\n");
        EXPECT_NE(e.find("without draws the matrix is a product of 'values' lists"), std::string::npos) << e;
    }
    {
        std::string a = "[", b = "[";
        for (int i = 0; i < 101; ++i) a += std::to_string(i + 1) + (i < 100 ? ", " : "]");
        for (int i = 0; i < 100; ++i) b += std::to_string(i + 1) + (i < 99 ? ", " : "]");
        const std::string e = err("matrix:\n  vary:\n    seed: {values: " + a + "}\n    duration_s: {values: " + b + "}\n");
        EXPECT_NE(e.find("more than 10000 instances"), std::string::npos) << e;
    }
    {
        const std::string e = err("matrix:\n  draws: 2\n  vary:\n    seed: {integers: [1, 9]}\n  criteria:\n    failsafe_latency_ms: {p90: {max: 1}}\n");
        EXPECT_NE(e.find(":11: unknown key 'p90' in campaign criterion failsafe_latency_ms"), std::string::npos) << e;
    }
    // A drawn value the case's schema refuses: the instance's error names the matrix's line.
    EXPECT_NE(err("matrix:\n  draws: 2\n  vary:\n    duration_s: {uniform: [-5, -1]}\n").find("'duration_s' = -"), std::string::npos);
}

TEST(CampaignStats, NearestRankOnWorkedNumbers) {
    // Nearest rank (the value at rank ceil(P n / 100)): for 1..20, p50 is the 10th, p95 the
    // 19th, p99 the 20th; for 5 values, p50 is the 3rd, p95 and p99 the 5th.
    std::vector<double> v;
    for (int i = 1; i <= 20; ++i) v.push_back(i);
    EXPECT_EQ(nearest_rank(v, 50), 10);
    EXPECT_EQ(nearest_rank(v, 95), 19);
    EXPECT_EQ(nearest_rank(v, 99), 20);
    EXPECT_EQ(nearest_rank({15, 20, 35, 40, 50}, 50), 35);
    EXPECT_EQ(nearest_rank({15, 20, 35, 40, 50}, 95), 50);
    EXPECT_EQ(nearest_rank({3}, 1), 3);
    EXPECT_TRUE(std::isnan(nearest_rank({}, 50)));
}
