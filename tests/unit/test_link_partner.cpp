// SPDX-License-Identifier: MIT
// Both ends of the link as the bench sees them (harness/src/runtime): the partner's bytes
// one UART frame apart at the baud (10 bits a frame), a message waiting for the one before
// it, the link faults; and the firmware's frames, made by the protocol's own encoder,
// decoded into events, telemetry and the facts status.json gives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "link_protocol.hpp"
#include "runtime/firmware_reports.hpp"
#include "runtime/link_partner.hpp"
#include "test_sink.hpp"

using namespace hil;

namespace {
constexpr double kBaud = 230400;
constexpr Time kFrame_ns = 43'403;  // 10 bits at 230400 baud: 43.4028 us

std::vector<std::pair<Time, uint8_t>> delivered(const std::vector<TimedBytes> &messages, const std::vector<FaultSpec> &faults,
                                                TestSink &log) {
    const FaultInjector injector(faults);
    LinkPartner link(messages, kBaud, injector, log);
    Scheduler sched;
    std::vector<std::pair<Time, uint8_t>> got;
    link.start(sched, [&](Time t, uint8_t b, double) { got.emplace_back(t, b); });
    sched.run_due(10'000'000'000);
    return got;
}

// The firmware's frame as the firmware encodes it, fed to the decoder byte by byte at t.
template <class Payload>
void send(FirmwareReports &fw, hlink::MsgType type, const Payload &p, Time t) {
    uint8_t buf[64];
    const unsigned n = hlink::encode(type, &p, sizeof p, buf);
    for (unsigned i = 0; i < n; ++i) fw.feed(t + i * kFrame_ns, buf[i]);
}
}  // namespace

TEST(LinkPartner, BytesGoOutOneFrameApartAndAMessageWaitsForTheLine) {
    TestSink log;
    const auto got = delivered({{1'000'000, {1, 2, 3}, "first"}, {1'050'000, {4}, "second"}}, {}, log);
    const std::vector<std::pair<Time, uint8_t>> expected = {
        {1'000'000 + kFrame_ns, 1}, {1'000'000 + 2 * kFrame_ns, 2}, {1'000'000 + 3 * kFrame_ns, 3},
        {1'000'000 + 4 * kFrame_ns, 4}};  // due at 1.05 ms, the line busy until 1.130 ms
    EXPECT_EQ(got, expected);
    EXPECT_EQ(log.events, (std::vector<std::string>{"link_tx: first", "link_tx: second"}));
}

TEST(LinkPartner, ADelayedMessageGoesOutLaterAndBehindOnesSentAfterIt) {
    TestSink log;
    const auto got = delivered({{1'000'000, {7}, "delayed"}, {2'000'000, {8}, "on time"}},
                               {{"link_delay", "rx", 0, 0.0015, 0.002}}, log);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0], (std::pair<Time, uint8_t>{2'000'000 + kFrame_ns, 8}));
    EXPECT_EQ(got[1], (std::pair<Time, uint8_t>{3'000'000 + kFrame_ns, 7}));
}

TEST(LinkPartner, ALostLinkDropsTheBytesAndACorruptOneFlipsBit4) {
    TestSink log;
    const auto got = delivered({{0, {0x41, 0x42}, "a"}, {10'000'000, {0x43}, "b"}},
                               {{"link_lost", "rx", 0, 0.005, 0}, {"link_corrupt", "rx", 0.005, 1, 0}}, log);
    EXPECT_EQ(got, (std::vector<std::pair<Time, uint8_t>>{{10'000'000 + kFrame_ns, 0x53}}));
}

TEST(LinkPartner, ATransmitterOffItsBaudSendsItsBytesAtItsOwnRate) {
    TestSink log;
    const std::vector<FaultSpec> faults = {{"link_baud_error", "rx", 0.001, 0.002, -0.08}};
    const FaultInjector injector(faults);
    LinkPartner link({{0, {1}, "before"}, {1'000'000, {2, 3}, "slow"}, {2'000'000, {4}, "after"}}, kBaud, injector, log);
    Scheduler sched;
    std::vector<std::pair<Time, double>> got;
    link.start(sched, [&](Time t, uint8_t, double baud) { got.emplace_back(t, baud); });
    sched.run_due(10'000'000);
    const Time slow_frame = 47'177;  // 10 bits at 0.92 x 230400 baud: 47.1769 us
    const std::vector<std::pair<Time, double>> expected = {{kFrame_ns, kBaud},
                                                           {1'000'000 + slow_frame, kBaud * 0.92},
                                                           {1'000'000 + 2 * slow_frame, kBaud * 0.92},
                                                           {2'000'000 + kFrame_ns, kBaud}};
    EXPECT_EQ(got, expected);
}

TEST(FirmwareReports, ABootFrameIsAnEventAndTheFirmwaresFacts) {
    TestSink log;
    FirmwareReports fw(log, [](Time) {});
    hlink::Boot boot{};
    boot.protocol = 3;
    boot.firmware_version = 7;
    boot.faults = 0x0102;
    boot.reset_flags = 0x0C;
    boot.param_source = 1;
    send(fw, hlink::MsgType::Boot, boot, 1000);
    EXPECT_EQ(log.events, (std::vector<std::string>{"fw_boot: protocol 3 firmware 7 faults 0x0102 reset_flags 0x0C param_source 1"}));
    EXPECT_EQ(fw.boot_frames(), 1u);
    const nlohmann::json j = fw.json();
    EXPECT_EQ(j["boots"], 1);
    EXPECT_EQ(j["boot_faults"], 0x0102);
    EXPECT_EQ(j["boot_reset_flags"], 12);
    EXPECT_FALSE(j.contains("max_work_us"));  // no telemetry yet
}

TEST(FirmwareReports, TelemetryReplacesTheLastFrameOnceThePlantHasReachedIt) {
    TestSink log;
    std::vector<Time> settled;
    FirmwareReports fw(log, [&](Time t) { settled.push_back(t); });
    hlink::Telemetry tm{};
    tm.loop_count = 41;
    tm.work_us = 800;
    tm.stack_free = 15000;
    send(fw, hlink::MsgType::Telemetry, tm, 0);
    tm.work_us = 700;
    tm.stack_free = 14000;
    send(fw, hlink::MsgType::Telemetry, tm, 5'000'000);
    ASSERT_EQ(settled.size(), 2u);
    EXPECT_GT(settled[1], 5'000'000);  // at the frame's last byte
    EXPECT_EQ(fw.telemetry().stack_free, 14000);
    EXPECT_EQ(fw.telemetry_frames(), 2u);
    const nlohmann::json j = fw.json();
    EXPECT_EQ(j["max_work_us"], 800);
    EXPECT_EQ(j["min_stack_free_bytes"], 14000);
}

TEST(FirmwareReports, AFrameCutShortByAGapIsDroppedAndTheNextOneRead) {
    TestSink log;
    FirmwareReports fw(log, [](Time) {});
    hlink::ParamsSaved saved{0, 5};
    uint8_t buf[32];
    hlink::encode(hlink::MsgType::ParamsSaved, &saved, sizeof saved, buf);
    for (unsigned i = 0; i < 3; ++i) fw.feed(i * kFrame_ns, buf[i]);  // the sender stops mid-frame
    send(fw, hlink::MsgType::ParamsSaved, saved, 5'000'000);
    EXPECT_EQ(fw.frames_dropped(), 1u);
    EXPECT_EQ(log.events, (std::vector<std::string>{"fw_params_saved: result 0 sequence 5"}));
    EXPECT_EQ(fw.json()["saves"], 1);
}

TEST(FirmwareReports, AParameterReadBackIsGivenAsItsNineDigitsSay) {
    TestSink log;
    FirmwareReports fw(log, [](Time) {});
    const hlink::ParamSpec &first = hlink::kParamSpecs[0], &second = hlink::kParamSpecs[1];
    send(fw, hlink::MsgType::ParamValue, hlink::ParamValue{static_cast<uint8_t>(first.id), 1, 0.1f}, 0);
    send(fw, hlink::MsgType::ParamValue, hlink::ParamValue{static_cast<uint8_t>(second.id), 1, 35.0f}, 1'000'000);
    const nlohmann::json j = fw.json();
    EXPECT_EQ(j["param"][first.name].get<double>(), 0.100000001);  // "%.9g" of 0.1f
    EXPECT_TRUE(j["param"][second.name].is_number_integer()) << j.dump();  // "35", as the text always said
    EXPECT_EQ(log.events, (std::vector<std::string>{std::string("fw_param: ") + first.name + " 0.100000001",
                                                    std::string("fw_param: ") + second.name + " 35"}));
    EXPECT_TRUE(float_json(std::nanf("")).is_null());
}
