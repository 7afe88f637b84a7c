// SPDX-License-Identifier: MIT
// The bench's gaps apart from the firmware's mistakes: which report each access makes
// (an unmodelled block, a block the bench leaves out, a clock that is off per RM0091
// 6.4.6-6.4.8, a reserved address per 2.2.2), how the session's counter keys and bounds
// them, and a debugger's read that leaves a data register's RXNE as it was.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "chip_host.hpp"
#include "hil/findings.hpp"
#include "hil/stm32f072.hpp"

using namespace hil;

namespace {
// Keeps each report with its kind, address and scope.
struct Report {
    Finding kind;
    uint32_t addr;
    GapScope scope;
    std::string what;
};
struct KindSink : EventSink {
    std::vector<Report> reports;
    void event(Time, const char *, const std::string &) override {}
    void guest_error(Time, uint32_t addr, const std::string &what) override {
        reports.push_back({Finding::guest_error, addr, GapScope::access, what});
    }
    void unmodelled(Time, uint32_t addr, const std::string &what, GapScope scope) override {
        reports.push_back({Finding::unmodelled, addr, scope, what});
    }
};
struct Chip {
    KindSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f072 chip{sink, sched, bus,
                   test_host()};
    Chip() { chip.system_reset(0, Stm32f0Rcc::ResetCause::PowerOn); }
    uint32_t rd(uint32_t a, Time t = 0) {
        uint32_t v = 0;
        chip.read(a, 4, t, v);
        return v;
    }
    void wr(uint32_t a, uint32_t v, Time t = 0) { chip.write(a, 4, v, t); }
    // The one report the last access made.
    Report only() {
        EXPECT_EQ(sink.reports.size(), 1u);
        Report r = sink.reports.empty() ? Report{Finding::guest_error, 0, GapScope::access, "(none)"} : sink.reports.back();
        sink.reports.clear();
        return r;
    }
};
constexpr uint32_t kCrsCr = 0x40006C00u, kUsbIstr = 0x40005C44u, kCanMcr = 0x40006400u, kTim3Psc = 0x40000428u;
constexpr uint32_t kApb1Enr = 0x4002101Cu, kApb2Enr = 0x40021018u, kRccBdcr = 0x40021020u, kUsart1 = 0x40013800u;
}  // namespace

TEST(Findings, AnUnmodelledBlockIsTheBenchsGap) {
    Chip c;
    c.rd(kCrsCr);
    const Report r = c.only();
    EXPECT_EQ(r.kind, Finding::unmodelled);
    EXPECT_EQ(r.addr, kCrsCr);
    EXPECT_EQ(r.scope, GapScope::access);
    EXPECT_EQ(r.what, "CRS not modelled");
    EXPECT_STREQ(c.chip.block_at(kCrsCr + 4).name, "CRS");
    EXPECT_EQ(c.chip.block_at(kCrsCr + 4).base, kCrsCr);
}

TEST(Findings, ABlockTheBenchLeavesOutStandsForItself) {
    Chip c;
    c.rd(kUsbIstr);
    EXPECT_EQ(c.only().scope, GapScope::block) << "USB is reported once for the block";
    c.wr(kCanMcr, 1);
    const Report r = c.only();
    EXPECT_EQ(r.kind, Finding::unmodelled);
    EXPECT_EQ(r.scope, GapScope::block);
}

TEST(Findings, AClockThatIsOffIsTheFirmwaresMistake) {
    Chip c;
    c.wr(kTim3Psc, 7);  // RM0091 6.4.8: TIM3EN is 0 after reset
    Report r = c.only();
    EXPECT_EQ(r.kind, Finding::guest_error);
    EXPECT_EQ(r.addr, kTim3Psc);
    EXPECT_NE(r.what.find("TIM3 written with its RCC clock disabled"), std::string::npos) << r.what;
    c.wr(kApb1Enr, 1u << 1);  // TIM3EN
    EXPECT_TRUE(c.sink.reports.empty());
    c.wr(kTim3Psc, 7);
    EXPECT_TRUE(c.sink.reports.empty()) << "clocked, the write is served";
    EXPECT_EQ(c.rd(kTim3Psc), 7u);
}

TEST(Findings, AReservedAddressIsABusErrorAndTheFirmwaresMistake) {
    Chip c;
    uint32_t v = 1;
    EXPECT_FALSE(c.chip.read(0x40000800u, 4, 0, v));  // no TIM4 on the F072 (RM0091 2.2.2)
    EXPECT_EQ(c.only().kind, Finding::guest_error);
}

TEST(Findings, FeaturesAModelLacksAreGapsAndForbiddenWritesAreMistakes) {
    Chip c;
    c.wr(kRccBdcr, 1);  // LSEON with PWR_CR.DBP = 0: the backup domain is write-protected (RM0091 5.1.4)
    EXPECT_EQ(c.only().kind, Finding::guest_error);
    c.wr(kApb2Enr, 1u << 14);  // USART1EN
    c.wr(kUsart1 + 0x0C, 69);
    c.wr(kUsart1 + 0x08, 1u << 5);  // CR3 SCEN: the smartcard mode is not modelled
    EXPECT_EQ(c.only().kind, Finding::unmodelled);
    c.wr(kUsart1 + 0x00, (1u << 10) | 1u);  // PCE | UE: parity is modelled (RM0091 27.5.2), no finding
    c.wr(kUsart1 + 0x0C, 70);  // RM0091 27.8.4: BRR written only while UE=0
    EXPECT_EQ(c.only().kind, Finding::guest_error);
    c.wr(kUsart1 + 0x1C, 0);  // ISR is read-only
    EXPECT_EQ(c.only().kind, Finding::guest_error);
}

TEST(Findings, ADebuggersReadLeavesRxneSet) {
    Chip c;
    c.wr(kApb2Enr, 1u << 14);
    c.wr(kUsart1 + 0x0C, 69);                 // 115200 baud at 8 MHz
    c.wr(kUsart1 + 0x00, (1u << 2) | 1u);     // RE | UE
    c.chip.usart1.receive(100'000, 0x5A, 115200);
    constexpr uint32_t kRxne = 1u << 5, kRdr = kUsart1 + 0x24, kIsr = kUsart1 + 0x1C;
    ASSERT_TRUE(c.rd(kIsr, 200'000) & kRxne);
    uint32_t v = 0;
    ASSERT_TRUE(c.chip.peek(kRdr, 4, 200'000, v));
    EXPECT_EQ(v, 0x5Au);
    EXPECT_TRUE(c.rd(kIsr, 200'000) & kRxne) << "a debugger's read of RDR must not clear RXNE";
    EXPECT_EQ(c.rd(kRdr, 200'000), 0x5Au);
    EXPECT_FALSE(c.rd(kIsr, 200'000) & kRxne) << "the firmware's read does (RM0091 27.8.8)";
    EXPECT_TRUE(c.sink.reports.empty());
}

TEST(FindingCounter, CountsPerKindBlockRegisterAndPc) {
    FindingCounter f;
    static const char *const kUsb = "USB", *const kTim3 = "TIM3";
    for (int i = 0; i < 1000; ++i) f.count({Finding::unmodelled, kUsb, 0, 0}, 10 + i);
    EXPECT_EQ(f.count({Finding::guest_error, kTim3, 0x28, 0x08000100}, 5), 1u);
    EXPECT_EQ(f.count({Finding::guest_error, kTim3, 0x28, 0x08000100}, 6), 2u);
    EXPECT_EQ(f.count({Finding::guest_error, kTim3, 0x28, 0x08000104}, 7), 1u) << "another PC is another key";
    EXPECT_EQ(f.count({Finding::guest_error, kTim3, 0x2C, 0x08000100}, 8), 1u) << "another register is another key";
    EXPECT_EQ(f.count({Finding::unmodelled, kTim3, 0x28, 0x08000100}, 9), 1u) << "another kind is another key";
    EXPECT_EQ(f.total(Finding::unmodelled), 1001u);
    EXPECT_EQ(f.total(Finding::guest_error), 4u);
    EXPECT_EQ(f.keys(), 5u);
    const auto top = f.top(2);
    ASSERT_EQ(top.size(), 2u);
    EXPECT_STREQ(top[0].key.block, "USB");
    EXPECT_EQ(top[0].count, 1000u);
    EXPECT_EQ(top[0].first, 10);
    EXPECT_EQ(top[1].count, 2u);
    EXPECT_EQ(top[1].key.pc, 0x08000100u);
    EXPECT_EQ(top[1].first, 5);
}

TEST(FindingCounter, StaysBoundedPastItsKeys) {
    FindingCounter f;
    static const char *const kNone = "none";
    for (uint32_t i = 0; i < FindingCounter::kMaxKeys + 100; ++i) {
        const uint64_t n = f.count({Finding::guest_error, kNone, i * 4, 0x08000200}, i);
        if (i < FindingCounter::kMaxKeys) EXPECT_EQ(n, 1u);
        else EXPECT_GT(n, FindingCounter::kLoggedPerKey) << "a key past the table is counted, never logged";
    }
    EXPECT_EQ(f.keys(), FindingCounter::kMaxKeys);
    EXPECT_EQ(f.total(Finding::guest_error), FindingCounter::kMaxKeys + 100);
    const auto top = f.top(FindingCounter::kMaxKeys + 10);
    EXPECT_EQ(top.size(), FindingCounter::kMaxKeys + 1);
    EXPECT_STREQ(top.front().key.block, FindingCounter::kOverflowBlock);
    EXPECT_EQ(top.front().count, 100u);
}
