// SPDX-License-Identifier: MIT
// hil tune's options: --vary NAME=LO..HI, --minimize METRIC, --subject-to METRIC<=X parsed
// and checked; a bad one is a usage error (64) that names the option. No emulator runs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "cli_tune.hpp"

namespace {

using hil::TuneConstraint;
using hil::TuneVary;

TEST(TuneOptions, VaryReadsNameAndRange) {
    TuneVary v;
    ASSERT_EQ(hil::parse_vary("gamma=0.2..1.5", v), "");
    EXPECT_EQ(v.name, "gamma");
    EXPECT_DOUBLE_EQ(v.lo, 0.2);
    EXPECT_DOUBLE_EQ(v.hi, 1.5);
    EXPECT_EQ(v.lo_text, "0.2");
    EXPECT_EQ(v.hi_text, "1.5");
    ASSERT_EQ(hil::parse_vary("kp=1e-2..2", v), "");
    EXPECT_DOUBLE_EQ(v.lo, 0.01);
}

TEST(TuneOptions, VaryRefusesWhatIsNotARange) {
    TuneVary v;
    const auto refused = [&](const std::string &text, const std::string &why) {
        const std::string got = hil::parse_vary(text, v);
        EXPECT_NE(got.find(why), std::string::npos) << text << " -> '" << got << "', expected to contain '" << why << "'";
    };
    refused("kp", "is not NAME=LO..HI");
    refused("kp=0.1", "is not NAME=LO..HI");
    refused("kp..1=0", "is not NAME=LO..HI");
    refused("no_such=0..1", "unknown firmware parameter 'no_such'");
    refused("kp=1..0.5", "LO must be below HI");
    refused("kp=0.5..0.5", "LO must be below HI");
    refused("kp=nan..1", "LO 'nan' is not a finite number");
    refused("kp=0..inf", "HI 'inf' is not a finite number");
    refused("kp=0..1x", "HI '1x' is not a finite number");
    refused("kp=..1", "LO '' is not a finite number");
    refused("kp=-1..1", "outside kp's range [0, 10]");
    refused("gamma=0..7", "outside gamma's range");
}

TEST(TuneOptions, ConstraintReadsMetricSideAndBound) {
    TuneConstraint k;
    ASSERT_EQ(hil::parse_constraint("overshoot_pct<=5", k), "");
    EXPECT_EQ(k.metric, "overshoot_pct");
    EXPECT_TRUE(k.at_most);
    EXPECT_DOUBLE_EQ(k.bound, 5);
    EXPECT_EQ(k.text(), "overshoot_pct<=5");
    ASSERT_EQ(hil::parse_constraint("deadline.missed_periods>=-0.5", k), "");
    EXPECT_FALSE(k.at_most);
    EXPECT_DOUBLE_EQ(k.bound, -0.5);
    ASSERT_EQ(hil::parse_constraint("firmware.param.kp<=1", k), "");
}

TEST(TuneOptions, ConstraintRefusesUnknownMetricsAndBadBounds) {
    TuneConstraint k;
    EXPECT_NE(hil::parse_constraint("overshoot_pct=5", k).find("is not METRIC<=X or METRIC>=X"), std::string::npos);
    EXPECT_NE(hil::parse_constraint("overshot_pct<=5", k).find("unknown metric 'overshot_pct'"), std::string::npos);
    EXPECT_NE(hil::parse_constraint("console<=5", k).find("unknown metric 'console'"), std::string::npos);  // not a number
    EXPECT_NE(hil::parse_constraint("overshoot_pct<=nan", k).find("the bound 'nan' is not a finite number"), std::string::npos);
    EXPECT_NE(hil::parse_constraint("overshoot_pct<=", k).find("is not a finite number"), std::string::npos);
    EXPECT_NE(hil::parse_constraint("firmware.param.nope<=1", k).find("unknown metric"), std::string::npos);
}

TEST(TuneOptions, MinimizeTakesNumericCriterionMetricsOnly) {
    EXPECT_EQ(hil::check_tune_metric("settling_time_s"), "");
    EXPECT_EQ(hil::check_tune_metric("deadline.worst_latency_us"), "");
    EXPECT_NE(hil::check_tune_metric("settling_time"), "");
    EXPECT_NE(hil::check_tune_metric("events"), "");
    EXPECT_NE(hil::check_tune_metric(""), "");
}

// The whole command line as `hil` parses it: the exit status and what stderr says.
struct Outcome {
    int code;
    std::string err;
};
Outcome hil_tune(std::vector<std::string> args) {
    CLI::App hil{"test", "hil"};
    hil::set_up_hil(hil, "test", "");
    hil::Action chosen;
    hil::add_tune_command(hil, chosen);
    args.insert(args.begin(), {"hil", "tune"});
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    const int code = hil::run_command_line(hil, chosen, static_cast<int>(argv.size()), argv.data());
    testing::internal::GetCapturedStdout();
    return {code, testing::internal::GetCapturedStderr()};
}

void expect_usage_error(const std::vector<std::string> &args, const std::string &message) {
    const Outcome o = hil_tune(args);
    EXPECT_EQ(o.code, hil::kUsage) << o.err;
    EXPECT_NE(o.err.find(message), std::string::npos) << "stderr: " << o.err << "\nexpected to contain: " << message;
}

TEST(TuneCommandLine, BadOptionsExit64NamingTheOption) {
    const std::string c = "case.yaml";
    expect_usage_error({c, "--vary", "kp=1..0", "--minimize", "settling_time_s"}, "hil tune: --vary: kp=1..0: LO must be below HI");
    expect_usage_error({c, "--vary", "kq=0..1", "--minimize", "settling_time_s"}, "--vary: kq=0..1: unknown firmware parameter 'kq'");
    expect_usage_error({c, "--vary", "kp=0..nan", "--minimize", "settling_time_s"}, "--vary: kp=0..nan: HI 'nan' is not a finite number");
    expect_usage_error({c, "--vary", "kp=0..1", "--minimize", "settling"}, "--minimize: unknown metric 'settling'");
    expect_usage_error({c, "--vary", "kp=0..1", "--minimize", "settling_time_s", "--subject-to", "overshoot<=5"},
                       "--subject-to: overshoot<=5: unknown metric 'overshoot'");
    expect_usage_error({c, "--vary", "kp=0..1", "--vary", "kp=0..2", "--minimize", "settling_time_s"}, "--vary: kp is varied twice");
    expect_usage_error({c, "--vary", "kp=0..1", "--minimize", "settling_time_s", "--starts", "8", "--evaluations", "4"},
                       "--evaluations: 4 is fewer than the 8 starts");
    expect_usage_error({c, "--vary", "kp=0..1", "--minimize", "settling_time_s", "--jobs", "0"}, "--jobs: 0 not in 1..64");
    expect_usage_error({c, "--minimize", "settling_time_s"}, "--vary is required");
    expect_usage_error({c, "--vary", "kp=0..1"}, "--minimize is required");
}

TEST(TuneCommandLine, RepeatedVaryAndSubjectToAreAllKept) {
    // A bad second --vary is still seen: the option takes every occurrence, not the last.
    expect_usage_error({"case.yaml", "--vary", "kp=0..1", "--vary", "kd=2..1", "--minimize", "settling_time_s"}, "kd=2..1: LO must be below HI");
    expect_usage_error({"case.yaml", "--vary", "kp=0..1", "--vary", "kd=0..1", "--minimize", "settling_time_s", "--subject-to",
                        "bogus<=1", "--subject-to", "overshoot_pct<=5"},
                       "bogus<=1: unknown metric");
}

}  // namespace
