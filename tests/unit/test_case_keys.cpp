// SPDX-License-Identifier: MIT
// The case schema's rows are what the loader enforces (issue 16): for every scalar key, the
// ends of its row's range are accepted and just past them refused, with the row's own numbers;
// each choice is taken and no other word; the defaults are the ones cases have always had;
// likewise the rows of sensors and linear_model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "case_file.hpp"
#include "input_error.hpp"

using namespace hil;

namespace {

const char *kPath = "/tmp/hil_unit_case.yaml";

// A case of these lines after a first one (an empty file is no mapping): errors name line 2 on.
Case parse(const std::string &lines) { return parse_case("name: keys\n" + lines, kPath, rigs()); }

// A value as a case writes it, read back to the same double.
std::string written(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// Just past a bound: far enough to be another number as written, near enough to be "just".
double step(double v) { return v == 0 ? 1e-9 : std::fabs(v) * 1e-9; }

// The range as Reader::number prints it in its error.
std::string range_text(double min, double max) {
    std::ostringstream o;
    o.precision(12);  // as errors print a range: whole bounds as written
    o << "[" << min << ", " << max << "]";
    return o.str();
}

const CaseKeySpec &row(const std::string &key) {
    for (const auto &k : case_key_specs())
        if (key == k.key) return k;
    throw std::logic_error("no row " + key);
}

bool is_number_row(const CaseKeySpec &k) {
    return k.choices.empty() && (std::holds_alternative<double Case::*>(k.field) ||
                                 std::holds_alternative<std::optional<double> Case::*>(k.field) ||
                                 std::holds_alternative<uint64_t Case::*>(k.field));
}

// The member a number row sets, as the value written (an integer's before its scale); NaN if none.
double number_of(const CaseKeySpec &k, const Case &c) {
    if (const auto *f = std::get_if<double Case::*>(&k.field)) return c.**f;
    if (const auto *f = std::get_if<std::optional<double> Case::*>(&k.field)) return (c.**f) ? *(c.**f) : NAN;
    const uint64_t v = c.*std::get<uint64_t Case::*>(k.field);
    EXPECT_EQ(v % k.scale, 0u) << k.key;
    return static_cast<double>(v / k.scale);
}

// The keys a row's bounds depend on, each set to a value of its own range other than its default
// (so a bound that ignored its key would show): "" and that case.
std::vector<std::string> bound_contexts(const CaseKeySpec &k) {
    std::vector<std::string> out = {""};
    for (const KeyValue *b : {&k.min, &k.max})
        if (b->key) {
            const CaseKeySpec &other = row(b->key);
            const Case c;
            const double lo = key_value(other.min, c), hi = key_value(other.max, c);
            out.push_back(std::string(b->key) + ": " + written(lo + (hi - lo) / 7) + "\n");
        }
    return out;
}

int lines_in(const std::string &text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

}  // namespace

TEST(CaseKeys, ANumberRowsEndsAreAcceptedAndJustPastThemRefused) {
    int rows = 0;
    for (const auto &k : case_key_specs()) {
        if (!is_number_row(k)) continue;
        ++rows;
        for (const std::string &context : bound_contexts(k)) {
            const Case in_context = parse(context);
            const double lo = key_value(k.min, in_context), hi = key_value(k.max, in_context);
            const std::string at = std::string(kPath) + ":" + std::to_string(lines_in(context) + 2) + ": '" + k.key + "'";
            const auto with = [&](double v) { return context + k.key + ": " + written(v) + "\n"; };
            for (const double v : {lo, hi}) {
                const std::string text = with(v), e = error_of([&] { parse(text); });
                EXPECT_EQ(e, "") << text;
                if (e.empty()) {
                    EXPECT_EQ(number_of(k, parse(text)), v) << text;
                }
            }
            const double above = hi + step(hi);
            EXPECT_EQ(error_of([&] { parse(with(above)); }),
                      at + " = " + written(above) + " is out of range " + range_text(k.zero_means ? 0.0 : lo, hi))
                << with(above);
            const double below = lo - step(lo);
            if (k.zero_means) {
                std::ostringstream message;
                message << at << " is 0 (" << k.zero_means << ") or at least " << lo << " " << k.unit << " (" << k.zero_why << ")";
                EXPECT_EQ(error_of([&] { parse(with(below)); }), message.str()) << with(below);
                EXPECT_EQ(number_of(k, parse(with(0))), 0.0) << k.key << ": 0 is allowed";
                EXPECT_EQ(error_of([&] { parse(with(-1e-9)); }), at + " = " + written(-1e-9) + " is out of range " + range_text(0, hi));
            } else {
                EXPECT_EQ(error_of([&] { parse(with(below)); }), at + " = " + written(below) + " is out of range " + range_text(lo, hi))
                    << with(below);
            }
            if (k.null_means) {
                EXPECT_TRUE(std::isnan(number_of(k, parse(context + k.key + ": null\n")))) << k.key;
            } else {
                EXPECT_NE(error_of([&] { parse(context + k.key + ": null\n"); }), "") << k.key << ": null is refused";
            }
        }
    }
    EXPECT_GE(rows, 12);
}

TEST(CaseKeys, AChoiceRowTakesItsValuesAndNoOther) {
    int rows = 0;
    for (const auto &k : case_key_specs()) {
        if (k.choices.empty()) continue;
        ++rows;
        EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), k.default_text), k.choices.end()) << k.key;
        const std::string none = std::string(kPath) + ":2: '" + k.key + "' must be one of ";
        for (const auto &value : k.choices) {
            const Case c = parse(std::string(k.key) + ": " + value + "\n");
            if (const auto *f = std::get_if<std::string Case::*>(&k.field)) EXPECT_EQ(c.**f, value);
            else EXPECT_EQ(c.*std::get<unsigned Case::*>(k.field), std::stoul(value));
        }
        const bool numbers = std::holds_alternative<unsigned Case::*>(k.field);
        const std::string other = numbers ? std::to_string(std::stoul(k.choices.front()) + 1) : k.choices.front() + "x";
        const std::string e = error_of([&] { parse(std::string(k.key) + ": " + other + "\n"); });
        EXPECT_EQ(e.rfind(none, 0), 0u) << e;
        for (const auto &value : k.choices) EXPECT_NE(e.find(value), std::string::npos) << e;
    }
    EXPECT_EQ(rows, 3);  // plant, instruction_ns, mode
}

TEST(CaseKeys, BooleanAndTextRowsAreReadAsTheySay) {
    for (const auto &k : case_key_specs()) {
        if (const auto *f = std::get_if<bool Case::*>(&k.field)) {
            EXPECT_TRUE(k.default_text == "true" || k.default_text == "false") << k.key;
            EXPECT_TRUE(parse(std::string(k.key) + ": true\n").**f);
            EXPECT_FALSE(parse(std::string(k.key) + ": false\n").**f);
            EXPECT_EQ(error_of([&] { parse(std::string(k.key) + ": maybe\n"); }),
                      std::string(kPath) + ":2: '" + k.key + "' must be true or false");
        }
        const auto *f = std::get_if<std::string Case::*>(&k.field);
        if (!f || !k.choices.empty()) continue;
        EXPECT_EQ(parse(std::string(k.key) + ": '" + std::string(k.max_len, 'x') + "'\n").**f, std::string(k.max_len, 'x'));
        EXPECT_EQ(error_of([&] { parse(std::string(k.key) + ": '" + std::string(k.max_len + 1, 'x') + "'\n"); }),
                  std::string(kPath) + ":2: '" + k.key + "' is longer than " + std::to_string(k.max_len) + " characters");
    }
}

// The defaults as cases have always had them (struct Case before the table), not as the rows say.
TEST(CaseKeys, DefaultsAreTheOnesCasesHaveAlwaysHad) {
    for (const Case &c : {Case(), parse("")}) {
        EXPECT_EQ(c.plant, "rig");
        EXPECT_EQ(c.initial_angle_rad, 0.0);
        EXPECT_EQ(c.duration_s, 10.0);
        EXPECT_EQ(c.seed, 1u);
        EXPECT_EQ(c.wall_timeout_s, 60.0 + 10 * 10.0);
        EXPECT_EQ(c.instruction_ns, 32u);
        EXPECT_TRUE(c.link);
        EXPECT_EQ(c.link_heartbeat_s, 0.1);
        EXPECT_EQ(c.mode, "cnf");
        EXPECT_FALSE(c.observer);
        EXPECT_EQ(c.setup_at_s, 0.05);
        EXPECT_EQ(c.arm_at_s.value_or(-1), 1.5);
        EXPECT_FALSE(c.save_params_at_s);
        EXPECT_FALSE(c.read_params_at_s);
        EXPECT_EQ(c.reference_update_s, 0.01);
        EXPECT_EQ(c.max_file_bytes, 256ull << 20);
        EXPECT_EQ(c.max_bundle_bytes, 1024ull << 20);
        EXPECT_EQ(c.description, "");
        EXPECT_EQ(c.gyro.axis[0].bias, 0.5);
        EXPECT_EQ(c.gyro.axis[1].bias, -0.3);
        EXPECT_EQ(c.gyro.axis[2].bias, 0.2);
    }
    const Case c = parse("duration_s: 2\n");
    EXPECT_EQ(c.wall_timeout_s, 80.0);  // 60 s + 10 x duration_s
    EXPECT_EQ(c.gyro.seed, 3u);
    EXPECT_EQ(parse("seed: 7\n").imu.seed, 16u);
}

TEST(CaseKeys, ABoundOrDefaultNamesAnEarlierNumberKey) {
    const auto &keys = case_key_specs();
    for (size_t i = 0; i < keys.size(); ++i) {
        const KeyValue none(0.0);
        for (const KeyValue *v : {&keys[i].min, &keys[i].max, keys[i].default_number ? &*keys[i].default_number : &none}) {
            if (!v->key) continue;
            const auto it = std::find_if(keys.begin(), keys.begin() + i, [&](const CaseKeySpec &k) { return v->key == std::string(k.key); });
            ASSERT_NE(it, keys.begin() + i) << keys[i].key << " depends on " << v->key << ", not an earlier row";
            EXPECT_TRUE(std::holds_alternative<double Case::*>(it->field)) << v->key;
        }
    }
}

// The schema shows what the rows say: a few rows as the user reads them.
TEST(CaseKeys, TheSchemaShowsTheRows) {
    const std::string doc = case_schema_markdown();
    for (const char *line : {"| duration_s | number | s, [0.01, 3600] | 10 | virtual time of the run |",
                             "| wall_timeout_s | number | s, [1, 36000] | 60 + 10 duration_s |",
                             "| link_heartbeat_s | number | s, 0 or [0.01, 60] | 0.1 | the reference is re-sent this often (0: never) |",
                             "| arm_at_s | number or null | s, [0, duration_s] | 1.5 | when Arm is sent (null: never) |",
                             "| instruction_ns | 32 \\| 64 \\| 128 \\| 256 | ns | 32 |", "| seed | integer | [0, 4294967295] | 1 |",
                             "| max_file_mb | integer | MiB, [1, 65536] | 256 |", "| mode | off \\| pd \\| cnf \\| identify |  | cnf |",
                             "| gyro_bias_dps | dps | [-100, 100] | [0.5, -0.3, 0.2] |", "| period_s | s | [0.0001, 0.1] | 0.005 |"})
        EXPECT_NE(doc.find(line), std::string::npos) << line;
}

TEST(CaseKeys, SensorErrorRowsAreWhatTheLoaderEnforces) {
    for (const auto &s : sensor_error_specs()) {
        const auto with = [&](double v) {
            const std::string x = written(v);
            return std::string("sensors:\n  ") + s.key + ": " + (s.per_axis ? "[" + x + ", " + x + ", " + x + "]" : x) + "\n";
        };
        for (const double v : {s.min, s.max}) {
            Case c = parse(with(v));
            for (int a = 0; a < 3; ++a) EXPECT_EQ(s.axis(c, a).*(s.field), v) << s.key << " axis " << a;
        }
        for (const double v : {s.min - step(s.min), s.max + step(s.max)})
            EXPECT_EQ(error_of([&] { parse(with(v)); }), std::string(kPath) + ":3: '" + s.key + "' = " + written(v) +
                                                             " is out of range " + range_text(s.min, s.max));
    }
}

TEST(CaseKeys, LinearModelRowsAreWhatTheLoaderEnforces) {
    for (const auto &k : linear_model_key_specs()) {
        const auto with = [&](double v) { return std::string("linear_model:\n  ") + k.key + ": " + written(v) + "\n"; };
        for (const double v : {k.min, k.max}) EXPECT_EQ(parse(with(v)).linear.*(k.field), v) << k.key;
        for (const double v : {k.min - step(k.min), k.max + step(k.max)})
            EXPECT_EQ(error_of([&] { parse(with(v)); }), std::string(kPath) + ":3: '" + k.key + "' = " + written(v) +
                                                             " is out of range " + range_text(k.min, k.max));
    }
}
