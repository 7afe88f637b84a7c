// SPDX-License-Identifier: MIT
// What a run writes into its bundle (harness/src/runtime): the recorder's files and their
// lines, checked against printf's formatting; the findings report's keys and its logging
// bound; status.json, parsed back, with the texts the ctest scripts look for and its
// times exact to the nanosecond.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/finding_report.hpp"
#include "runtime/record_line.hpp"
#include "runtime/recorder.hpp"
#include "runtime/run_status.hpp"
#include "test_sink.hpp"

using namespace hil;
namespace fs = std::filesystem;

namespace {
std::string read_text(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
std::string printf_text(const char *format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}
RunConfig bundle_config(const std::string &name) {
    RunConfig cfg;
    cfg.bundle_dir = (fs::temp_directory_path() / ("hil_unit_" + name)).string();
    fs::remove_all(cfg.bundle_dir);
    fs::create_directories(cfg.bundle_dir);
    cfg.board.link.usart = 2;
    return cfg;
}
}  // namespace

TEST(RecordLine, FormatsAsPrintfDoes) {
    for (double v : {0.0, 1.5, -2.25e-7, 123456.789012345, 3.0e12}) {
        RecordLine general, fixed;
        general.num(v, 9);
        fixed.fixed(v, 6);
        EXPECT_EQ(std::string(general.data(), general.size()), printf_text("%.9g", v));
        EXPECT_EQ(std::string(fixed.data(), fixed.size()), printf_text("%.6f", v));
    }
    RecordLine l;
    l.i(-42).ch('\t').u(7).ch('\t').hex2(0x0A);
    EXPECT_EQ(std::string(l.data(), l.size()), "-42\t7\t0A");
}

TEST(RecordLine, ALongLineIsCutNotOverrun) {
    RecordLine l;
    const std::string text(5000, 'x');
    l.str(text.data(), text.size()).str(text.data(), text.size());
    EXPECT_EQ(l.size(), 1023u);
}

TEST(Recorder, WritesEachFileWithItsHeaderAndLines) {
    const RunConfig cfg = bundle_config("recorder");
    {
        Recorder r(cfg);
        ASSERT_TRUE(r.recording());
        r.event(1500, "fw_boot", "protocol 3");
        r.link_byte(2000, 'A');
        r.link_byte(2100, 0x03);
        for (uint8_t b : {uint8_t{'o'}, uint8_t{'k'}, uint8_t{'\n'}, uint8_t{0x07}}) r.console_byte(b);
        RigState s;
        s.angle_rad = 0.125;
        s.pulse_s = {1000e-6, 1500.5e-6, 0, 2000e-6};
        hlink::Telemetry fw{};
        fw.loop_count = 9;
        fw.angle_rad = 0.5f;
        r.trace_row(2'000'000, 0.25, s, fw);
        EXPECT_TRUE(r.capped().empty());
        r.close();
    }
    const fs::path dir = cfg.bundle_dir;
    EXPECT_EQ(read_text(dir / "events.tsv"), "t_ns\tkind\tdetail\n1500\tfw_boot\tprotocol 3\n");
    EXPECT_EQ(read_text(dir / "uart2_tx.tsv"), "t_ns\tbyte\tchar\n2000\t41\tA\n2100\t03\t.\n");  // the link's USART2
    EXPECT_EQ(read_text(dir / "console.txt"), "ok\n.");
    const std::string trace = read_text(dir / "trace.csv");
    const std::string row = trace.substr(trace.find('\n') + 1);
    EXPECT_EQ(row, "0.002000,0.25,0.125,0,0,1000.000,1500.500,0.000,2000.000,0,0.5,0,0,0,0,0,0,9,0,0\n");
    EXPECT_EQ(trace.rfind("t_s,reference_rad,angle_rad,", 0), 0u);
}

TEST(Recorder, ARunWithoutRecordingWritesNothing) {
    RunConfig cfg = bundle_config("recorder_off");
    cfg.record = false;
    Recorder r(cfg);
    EXPECT_FALSE(r.recording());
    EXPECT_FALSE(r.tracing());
    r.event(1, "x", "y");
    r.close();
    EXPECT_TRUE(fs::is_empty(cfg.bundle_dir));
}

TEST(FindingReport, CountsEveryReportAndLogsTheFirstFiveOfAKey) {
    TestSink log;
    FindingReport report(log, [] { return 0x08000123u; });
    const Stm32f072::BlockAt tim3{"TIM3", 0x40000400};
    const BusAccess write{true, true, 0x40000428, 7, 4};
    for (int i = 0; i < 8; ++i) report.report(Finding::guest_error, 1000 + i, tim3, 0x40000428, "clock off", GapScope::access, write);
    EXPECT_EQ(report.total(Finding::guest_error), 8u);
    ASSERT_EQ(log.events.size(), 5u);
    EXPECT_EQ(log.events[0], "guest_error: addr 0x40000428 pc 0x08000123: clock off (write 0x00000007, size 4)");
    EXPECT_NE(log.events[4].find("(logged 5 times: further reports"), std::string::npos) << log.events[4];
    const nlohmann::ordered_json j = report.json();
    EXPECT_EQ(j["keys"], 1);
    EXPECT_EQ(j["top"][0]["register"], "0x028");
    EXPECT_EQ(j["top"][0]["pc"], "0x08000123");
    EXPECT_EQ(j["top"][0]["count"], 8);
    EXPECT_EQ(j["top"][0]["first_s"].get<double>(), 1e-6);
}

TEST(FindingReport, AWholeBlockIsOneKeyLoggedOnce) {
    TestSink log;
    FindingReport report(log, [] { return 0x08000200u; });
    for (uint32_t reg : {0x40u, 0x44u, 0x48u})
        report.report(Finding::unmodelled, 5, {"USB", 0x40005C00}, 0x40005C00 + reg, "USB is not modelled", GapScope::block, {});
    EXPECT_EQ(report.total(Finding::unmodelled), 3u);
    ASSERT_EQ(log.events.size(), 1u);
    EXPECT_NE(log.events[0].find("reported once for the block"), std::string::npos);
    EXPECT_EQ(report.json()["top"][0]["register"], "*");
}

TEST(RunStatus, ParsesBackWithEveryCountAndTheTextsTheScriptsLookFor) {
    RunStatus st;
    st.ended = "duration";
    st.virtual_ns = 10'000'000'000;
    st.bus_accesses = 215822;
    st.debugger_accesses = 3;
    st.findings = {{"keys", 0}, {"logged_per_key", 5}, {"top", nlohmann::ordered_json::array()}};
    st.firmware = {{"boots", 1}, {"param", nlohmann::ordered_json::object()}};
    const std::string text = status_text(st);
    // tests/bounded_logs.cmake and tests/gdb_attach.sh grep these.
    EXPECT_NE(text.find("\"capped\": []"), std::string::npos) << text;
    EXPECT_NE(text.find("\"unmodelled_accesses\": 0,"), std::string::npos) << text;
    EXPECT_NE(text.find("\"guest_errors\": 0,"), std::string::npos) << text;
    EXPECT_NE(text.find("\"debugger_accesses\": 3,"), std::string::npos) << text;
    const nlohmann::json j = nlohmann::json::parse(text);
    EXPECT_EQ(j["ended"], "duration");
    EXPECT_EQ(j["virtual_s"].get<double>(), 10.0);
    EXPECT_EQ(j["bus_accesses"], 215822);
    EXPECT_EQ(j["findings"]["logged_per_key"], 5);
    EXPECT_EQ(j["firmware"]["boots"], 1);
    EXPECT_EQ(j.size(), 19u);
}

TEST(RunStatus, TimesAreExactToTheNanosecond) {
    // What "%.9f" of to_seconds(t) has always written, parsed back.
    for (Time t : {Time{1}, Time{999'999'999}, Time{3'000'000'007}, Time{123'456'789'123}, Time{10'000'000'000}}) {
        char b[64];
        std::snprintf(b, sizeof b, "%.9f", to_seconds(t));
        EXPECT_EQ(seconds_to_the_ns(t), std::strtod(b, nullptr)) << t;
    }
}

TEST(RunStatus, WritesTheFile) {
    const RunConfig cfg = bundle_config("status");
    RunStatus st;
    st.ended = "emulator exit";
    st.capped = {"events.tsv"};
    ASSERT_TRUE(write_status(cfg.bundle_dir + "/status.json", st));
    const nlohmann::json j = nlohmann::json::parse(read_text(fs::path(cfg.bundle_dir) / "status.json"));
    EXPECT_EQ(j["capped"], nlohmann::json::array({"events.tsv"}));
}
