// SPDX-License-Identifier: MIT
// The harness fails closed on untrusted input (issue 13): QEMU option values escaped,
// case names that cannot leave a folder, duplicate and non-scalar YAML keys, linear-time
// patterns, capped recordings.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "capped_file.hpp"
#include "case_file.hpp"
#include "pattern.hpp"
#include "runner.hpp"
#include "input_error.hpp"
#include "temp_file.hpp"

using namespace hil;

namespace {
Case parse(const std::string &text) { return parse_case(text, "/tmp/hil_unit_case.yaml", rigs()); }
std::string slurp(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

// QEMU's option parser (util/qemu-option.c) reads ",," as one comma inside a value and
// a single comma as the start of the next option.
TEST(QemuOptions, CommasInAValueAreDoubled) {
    EXPECT_EQ(qemu_opt_value("/out/x,lib=/tmp/evil.so/run.json"), "/out/x,,lib=/tmp/evil.so/run.json");
    EXPECT_EQ(qemu_opt_value("plain/path"), "plain/path");
    EXPECT_EQ(qemu_opt_value(",,"), ",,,,");
}

TEST(CaseName, OnlyWordsThatStayInOneFolder) {
    std::string why;
    for (const char *ok : {"fig7_cnf", "a.b-c_1", "X"}) EXPECT_TRUE(valid_case_name(ok, why)) << ok;
    for (const char *bad : {"", "../x", "..", ".hidden", "-opt", "a/b", "x,lib=y", "<script>", "a b", "tab\t"})
        EXPECT_FALSE(valid_case_name(bad, why)) << bad;
    EXPECT_FALSE(valid_case_name(std::string(101, 'a'), why));
}

TEST(CaseFile, ASecondBlockIsAnErrorNotDropped) {
    const std::string e = error_of([] { parse("duration_s: 1\ncriteria: {rise_time_s: {max: 0}}\ncriteria: {}\n"); });
    EXPECT_NE(e.find(":3: key 'criteria' given twice in one mapping (first on line 2)"), std::string::npos) << e;
}

TEST(CaseFile, DuplicateKeysInNestedMappingsAndListsAreErrors) {
    EXPECT_NE(error_of([] { parse("criteria:\n  guest_errors: {max: 0, max: 9}\n"); }).find("'max' given twice"), std::string::npos);
    EXPECT_NE(error_of([] { parse("faults:\n  - {type: link_lost, type: x, target: rx, start_s: 1}\n"); }).find("'type' given twice"),
              std::string::npos);
}

TEST(CaseFile, ANonScalarKeyIsAnErrorWithItsLine) {
    const std::string e = error_of([] { parse("duration_s: 1\n? [a, b]\n: 1\n"); });
    EXPECT_NE(e.find(":2: a key must be a plain word"), std::string::npos) << e;
}

TEST(CaseFile, ANameFromTheFileMustBeValidToo) {
    const std::string e = error_of([] { parse_case("duration_s: 1\n", "/tmp/x,lib=pwn.yaml", rigs()); });
    EXPECT_NE(e.find("(its file name) may hold only letters"), std::string::npos) << e;
}

TEST(CaseFile, HeartbeatTooShortToRunIsRefused) {
    EXPECT_NE(error_of([] { parse("link_heartbeat_s: 0.000001\n"); }).find("at least 0.01"), std::string::npos);
    EXPECT_EQ(parse("link_heartbeat_s: 0\n").link_heartbeat_s, 0.0);
}

TEST(CaseFile, AFileReferenceMustStayInTheCasesTree) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hil_unit_tree";
    std::filesystem::create_directories(dir / "case");
    std::ofstream(dir / "outside.yaml") << "kp: 0.1\n";
    std::ofstream(dir / "case" / "inside.yaml") << "kp: 0.1\n";
    const std::string case_path = (dir / "case" / "c.yaml").string();
    EXPECT_EQ(parse_case("params_file: inside.yaml\n", case_path, rigs()).params.at("kp"), 0.1);
    const std::string e = error_of([&] { parse_case("params_file: ../outside.yaml\n", case_path, rigs()); });
    EXPECT_NE(e.find("lies outside the case's tree"), std::string::npos) << e;
    CaseOptions allow;
    allow.allow_outside_paths = true;
    EXPECT_EQ(parse_case("params_file: ../outside.yaml\n", case_path, rigs(), allow).params.at("kp"), 0.1);
    EXPECT_NE(error_of([&] { parse_case("params_file: /dev/zero\n", case_path, rigs(), allow); }).find("not a regular file"),
              std::string::npos);
}

TEST(Pattern, LinesAreAnchoredAndBacktrackingCostsNothing) {
    EXPECT_TRUE(Pattern("count 2$").found_in("x count 2\nnext\n"));
    EXPECT_TRUE(Pattern("^next$").found_in("x count 2\nnext\n"));
    EXPECT_FALSE(Pattern("^count").found_in("x count 2\n"));
    // Exponential for a backtracking engine; RE2 answers in linear time.
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_FALSE(Pattern("(a*)*b").found_in(std::string(200000, 'a')));
    EXPECT_FALSE(Pattern("(.*.*)*@@@").found_in(std::string(50000, 'x')));
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);  // a hang, not a timing
    std::string why;
    EXPECT_FALSE(valid_pattern("(unclosed", why));
    EXPECT_FALSE(valid_pattern("(?!lookahead)", why));
}

TEST(CappedFile, StopsAtItsCapAndSaysWhatWasDropped) {
    const std::string path = write_temp("capped.tsv", "");
    RecordBudget budget{1 << 20};
    {
        CappedFile f;
        f.open(path, 10, budget);
        f.write("abcd\n", 5);
        f.write("efgh\n", 5);
        f.write("ijkl\n", 5);  // past 10 bytes: dropped
        f.write("m\n", 2);     // and everything after it
        EXPECT_TRUE(f.capped());
    }
    const std::string text = slurp(path);
    EXPECT_EQ(text.rfind("abcd\nefgh\n\nhilbench: hil_unit_capped.tsv capped at 10 bytes", 0), 0u) << text;
    EXPECT_NE(text.find("2 more writes (7 bytes) dropped"), std::string::npos) << text;
}

TEST(CappedFile, FilesShareTheBundlesBudget) {
    RecordBudget budget{8};
    CappedFile a, b;
    a.open(write_temp("budget_a", ""), 100, budget);
    b.open(write_temp("budget_b", ""), 100, budget);
    a.write("12345", 5);
    b.write("12345", 5);  // 3 bytes left in the bundle: dropped
    EXPECT_FALSE(a.capped());
    EXPECT_TRUE(b.capped());
    EXPECT_EQ(budget.left, 3u);
}
