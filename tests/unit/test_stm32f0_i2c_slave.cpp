// SPDX-License-Identifier: MIT
// I2C slave mode (RM0091 26.4.8 and on) driven by the bench's bus master: address matching
// (OAR1 7/10-bit, OAR2 with OA2MSK, the general call with GCEN), ADDR with ADDCODE and DIR,
// clock stretching until software acts, NOSTRETCH with OVR on overrun and underrun, SBC's
// per-byte ACK control, STOPF; the bench master's stretch timeout. Software is played by a
// poller that reads ISR every microsecond, as a polled HAL-style slave would; timing is
// checked against the bus clock (100 kHz: 10 us a bit).
#include <gtest/gtest.h>

#include <functional>

#include "hil/i2c_bench_master.hpp"
#include "hil/stm32f0_i2c.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::i2c;

namespace {
constexpr Time kUs = 1000;

struct TimedSink : TestSink {
    std::vector<std::pair<Time, std::string>> timed;
    void event(Time t, const char *kind, const std::string &text) override {
        TestSink::event(t, kind, text);
        timed.push_back({t, std::string(kind) + " " + text});
    }
};

struct Slave : ::testing::Test {
    TimedSink sink;
    Scheduler sched;
    I2cBus bus;
    bool irq = false;
    Stm32f0I2c i2c{"I2C1", sink, sched, bus, [this](bool l) { irq = l; }, [] { return uint64_t{8'000'000}; }};
    I2cBenchMaster master{"I2C1", sched, sink, i2c, [] { return true; }};
    Time now = 0;

    uint32_t rd(uint32_t off) { return i2c.read(off, 4, now); }
    void wr(uint32_t off, uint32_t v) { i2c.write(off, 4, v, now); }
    void own(uint8_t addr7, uint32_t cr1 = 0) {
        wr(OAR1, OA1EN.bit() | OA1_7.put(0, addr7));
        wr(CR1, PE.bit() | cr1);
    }
    I2cMasterTransfer transfer(uint16_t addr, std::vector<uint8_t> write, unsigned read) {
        I2cMasterTransfer t;
        t.address = addr;
        t.write = std::move(write);
        t.read = read;
        t.at = now + 10 * kUs;
        return t;
    }
    // Runs the bus and the software (fw, called every microsecond) until the master is idle.
    void run(const std::function<void()> &fw, Time limit = 100'000 * kUs) {
        for (const Time end = now + limit; now < end; now += kUs) {
            sched.run_due(now);
            if (master.idle()) return;
            fw();
            sched.run_due(now);
        }
        ADD_FAILURE() << "the transaction did not end";
    }
    // The time and text of the last i2c_master event.
    std::pair<Time, std::string> result() const {
        for (auto it = sink.timed.rbegin(); it != sink.timed.rend(); ++it)
            if (it->second.rfind("i2c_master ", 0) == 0) return *it;
        return {kNever, "(none)"};
    }
};

// A register map behind the slave: the master writes the register number, then reads from it.
struct RegisterSlave {
    explicit RegisterSlave(Slave &slave) : s(slave) {}
    Slave &s;
    uint8_t regs[8] = {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
    uint8_t reg = 0;
    std::vector<std::pair<uint8_t, bool>> matches;  // ADDCODE, DIR at each ADDR
    int stops = 0;
    Time tx_delay = 0, txis_seen = kNever;
    void operator()() {
        const uint32_t isr = s.rd(ISR);
        if (ADDR.on(isr)) {
            matches.push_back({static_cast<uint8_t>(ADDCODE.get(isr)), DIR.on(isr)});
            s.wr(ICR, ADDR.bit());
        }
        if (RXNE.on(isr)) reg = static_cast<uint8_t>(s.rd(RXDR) & 7u);
        if (TXIS.on(isr)) {
            if (txis_seen == kNever) txis_seen = s.now;
            if (s.now >= txis_seen + tx_delay) {
                s.wr(TXDR, regs[reg++ & 7u]);
                txis_seen = kNever;
            }
        }
        if (STOPF.on(isr)) {
            ++stops;
            s.wr(ICR, STOPF.bit());
        }
    }
};
}  // namespace

// 26.4.8: ADDR on a match of OA1 with ADDCODE and DIR (W, then R after the repeated START);
// the slave stretches SCL while ADDR is set; STOPF at the end; BUSY while the bus is taken.
TEST_F(Slave, AddressMatchWithDirThenARegisterRead) {
    own(0x42);
    RegisterSlave fw{*this};
    master.submit(transfer(0x42, {0x01}, 3));
    bool busy_seen = false;
    run([&] {
        busy_seen = busy_seen || BUSY.on(rd(ISR));
        fw();
    });
    EXPECT_EQ(result().second.substr(0, 37), "i2c_master I2C1 0x42 wrote 01 read 22");
    EXPECT_EQ(result().second, "i2c_master I2C1 0x42 wrote 01 read 22 33 44") << "software served ADDR at once: no stretch";
    ASSERT_EQ(fw.matches.size(), 2u);
    EXPECT_EQ(fw.matches[0], std::make_pair(uint8_t{0x42}, false));
    EXPECT_EQ(fw.matches[1], std::make_pair(uint8_t{0x42}, true));
    now += 10 * kUs;
    fw();
    EXPECT_EQ(fw.stops, 1);
    EXPECT_TRUE(busy_seen);
    EXPECT_FALSE(BUSY.on(rd(ISR)));
    // The caution of 26.4.8: the TXIS that came with the last byte's load was answered; that byte
    // stays in TXDR (TXE = 0) for the next read, unless software flushes it (TXE = 1).
    EXPECT_FALSE(TXE.on(rd(ISR)));
    EXPECT_TRUE(sink.errors.empty() && sink.gaps.empty());
}

// 26.4.8: another address is not acknowledged: no ADDR, and the STOP is not this slave's (no STOPF).
TEST_F(Slave, NoAckOnAnotherAddress) {
    own(0x42);
    const I2cMasterTransfer t = transfer(0x43, {0x01}, 0);
    master.submit(t);
    run([] {});
    EXPECT_EQ(result().second, "i2c_master I2C1 0x43 NACK on the address");
    EXPECT_EQ(result().first - t.at, 110 * kUs) << "START, 8 bits, the NACK, STOP: 11 periods of 10 us";
    EXPECT_FALSE(ADDR.on(rd(ISR)));
    EXPECT_FALSE(STOPF.on(rd(ISR)));
}

// 26.7.4: OA2MSK masks OA2's low bits; with a mask the reserved addresses 0000xxx and 1111xxx
// are never acknowledged; OA2 and OA2MSK are written only while OA2EN = 0.
TEST_F(Slave, SecondAddressUnderItsMask) {
    wr(OAR2, OA2EN.bit() | OA2.put(0, 0x50) | OA2MSK.put(0, 2));
    wr(CR1, PE.bit());
    const auto acks = [&](uint8_t a) {
        master.submit(transfer(a, {}, 0));
        run([&] {
            if (ADDR.on(rd(ISR))) wr(ICR, ADDR.bit());
        });
        return result().second.find("NACK") == std::string::npos;
    };
    EXPECT_TRUE(acks(0x50));
    EXPECT_TRUE(acks(0x53));
    EXPECT_FALSE(acks(0x54));
    wr(OAR2, OA2EN.bit() | OA2.put(0, 0x50) | OA2MSK.put(0, 7));
    EXPECT_EQ(sink.errors.size(), 1u) << "OA2MSK written while OA2EN = 1";
    wr(OAR2, 0);
    wr(OAR2, OA2EN.bit() | OA2MSK.put(0, 7));
    EXPECT_TRUE(acks(0x33)) << "OA2MSK = 7: every address";
    EXPECT_FALSE(acks(0x05)) << "0000xxx is reserved";
    EXPECT_FALSE(acks(0x7D)) << "1111xxx is reserved";
}

// 26.4.8: the general call address is acknowledged only with GCEN; ADDCODE is 0.
TEST_F(Slave, GeneralCallOnlyWithGcen) {
    own(0x42);
    master.submit(transfer(0x00, {0x06}, 0));
    run([] {});
    EXPECT_EQ(result().second, "i2c_master I2C1 0x00 NACK on the address");
    wr(CR1, PE.bit() | GCEN.bit());
    RegisterSlave fw{*this};
    const I2cMasterTransfer t = transfer(0x00, {0x06}, 0);
    master.submit(t);
    run([&] { fw(); });
    EXPECT_EQ(result().second, "i2c_master I2C1 0x00 wrote 06");
    EXPECT_EQ(result().first - t.at, 200 * kUs) << "START, 2 x 9 bits, STOP at 100 kHz, served without a stretch";
    ASSERT_EQ(fw.matches.size(), 1u);
    EXPECT_EQ(fw.matches[0], std::make_pair(uint8_t{0}, false));
}

// 26.4.8, slave transmitter with NOSTRETCH = 0: SCL is held low until software writes TXDR;
// the transaction takes its 20 bus clocks (START, address, one byte, STOP: 200 us at 100 kHz)
// plus what the slave held.
TEST_F(Slave, StretchingHoldsTheMasterUntilTxdrIsWritten) {
    own(0x42);
    RegisterSlave fw{*this};
    fw.tx_delay = 300 * kUs;
    const I2cMasterTransfer t = transfer(0x42, {}, 1);
    master.submit(t);
    run([&] { fw(); });
    const auto [end, text] = result();
    EXPECT_EQ(text.substr(0, 29), "i2c_master I2C1 0x42 read 11 ");
    const size_t at = text.find("stretched ");
    ASSERT_NE(at, std::string::npos) << text;
    const double stretched_us = std::stod(text.substr(at + 10));
    // ADDR at the address's 8th pulse (100 us), cleared at once, so TXIS is seen at the next poll
    // (101 us) and TXDR written 300 us later; the master reached its ACK pulse's end at 110 us.
    EXPECT_DOUBLE_EQ(stretched_us, 291.0);
    EXPECT_NEAR(static_cast<double>(end - t.at) / kUs - stretched_us, 200.0, 0.01) << "20 SCL periods of 10 us";
}

// 26.4.15 with NOSTRETCH = 1: a byte that finds RXDR full is lost, NACKed and sets OVR; a byte
// due while TXDR is empty goes out as 0xFF and sets OVR (underrun).
TEST_F(Slave, NostretchGivesOverrunAndUnderrun) {
    own(0x42, NOSTRETCH.bit());
    master.submit(transfer(0x42, {0x01, 0x02}, 0));
    run([] {});
    EXPECT_EQ(result().second, "i2c_master I2C1 0x42 NACK on byte 2 of the write; wrote 01");
    EXPECT_TRUE(OVR.on(rd(ISR)));
    EXPECT_EQ(rd(RXDR), 0x01u);
    wr(ICR, OVR.bit() | ADDR.bit() | STOPF.bit());
    wr(ISR, TXE.bit());  // TXDR empty
    master.submit(transfer(0x42, {}, 1));
    run([] {});
    EXPECT_EQ(result().second, "i2c_master I2C1 0x42 read FF");
    EXPECT_TRUE(OVR.on(rd(ISR)));
    EXPECT_TRUE(STOPF.on(rd(ISR)));
}

// The bench master waits at most its stretch timeout; then the transaction is a timeout, and
// once the slave lets SCL go the master sends its STOP (STOPF).
TEST_F(Slave, StretchTimeoutEndsTheTransaction) {
    own(0x42);
    I2cMasterTransfer t = transfer(0x42, {0x01}, 0);
    t.stretch_timeout = 1'000 * kUs;
    master.submit(t);
    for (; now < 1'200 * kUs; now += kUs) sched.run_due(now);
    EXPECT_EQ(result().second, "i2c_master I2C1 0x42 timeout: the slave held SCL low 1.000 ms before write byte 1");
    EXPECT_TRUE(ADDR.on(rd(ISR)));
    wr(ICR, ADDR.bit());
    now += 20 * kUs;
    sched.run_due(now);
    EXPECT_EQ(result().second, "i2c_master I2C1 0x42 STOP after the timeout, once the slave let SCL go");
    EXPECT_TRUE(STOPF.on(rd(ISR)));
}

// 26.4.8, 10-bit addressing: the header and the low byte with W give ADDR (DIR 0); the
// repeated START with the header and R gives ADDR again (DIR 1). ADDCODE holds the header
// (11110 and the address's two MSBs).
TEST_F(Slave, TenBitAddressWriteThenRead) {
    wr(OAR1, OA1EN.bit() | OA1MODE.bit() | OA1.put(0, 0x2A5));
    wr(CR1, PE.bit());
    RegisterSlave fw{*this};
    I2cMasterTransfer t = transfer(0x2A5, {0x02}, 2);
    t.ten_bit = true;
    master.submit(t);
    run([&] { fw(); });
    EXPECT_EQ(result().second.substr(0, 36), "i2c_master I2C1 0x2A5 wrote 02 read ");
    EXPECT_NE(result().second.find("read 33 44"), std::string::npos) << result().second;
    ASSERT_EQ(fw.matches.size(), 2u);
    EXPECT_EQ(fw.matches[0], std::make_pair(uint8_t{0x7A}, false));
    EXPECT_EQ(fw.matches[1], std::make_pair(uint8_t{0x7A}, true));
    t.address = 0x1A5;  // another header (A9:A8 = 01)
    master.submit(t);
    run([&] { fw(); });
    EXPECT_EQ(result().second, "i2c_master I2C1 0x1A5 NACK on the address");
    t.address = 0x2A4;  // the same header, another low byte
    master.submit(t);
    run([&] { fw(); });
    EXPECT_EQ(result().second, "i2c_master I2C1 0x2A4 NACK on the address");
    // A header with R alone addresses nobody: only after the full address with W (figure 282).
    i2c.bus_start(now);
    EXPECT_FALSE(i2c.bus_address(now, 0xF5));
    i2c.bus_stop(now);
}

// 26.4.8, slave byte control: with SBC, RELOAD and NBYTES = 1 each received byte sets TCR with
// SCL held before its ACK; software reads it and ACKs or NACKs (CR2.NACK) by writing NBYTES.
TEST_F(Slave, SlaveByteControlAcksEachByte) {
    own(0x42, SBC.bit());
    int got = 0;
    std::vector<uint8_t> bytes;
    master.submit(transfer(0x42, {0x0A, 0x0B, 0x0C, 0x0D}, 0));
    run([&] {
        const uint32_t isr = rd(ISR);
        if (ADDR.on(isr)) {
            wr(CR2, NBYTES.put(0, 1) | RELOAD.bit());
            wr(ICR, ADDR.bit());
        }
        if (TCR.on(isr)) {
            bytes.push_back(static_cast<uint8_t>(rd(RXDR)));
            ++got;
            wr(CR2, NBYTES.put(0, 1) | RELOAD.bit() | (got == 3 ? NACK.bit() : 0));
        }
    });
    EXPECT_EQ(result().second.substr(0, 54), "i2c_master I2C1 0x42 NACK on byte 3 of the write; wrot");
    EXPECT_EQ(bytes, (std::vector<uint8_t>{0x0A, 0x0B, 0x0C}));
    EXPECT_TRUE(sink.errors.empty() && sink.gaps.empty());
}

// A master that finds the chip's I2C busy as a master, or its lines not routed, moves nothing.
TEST(SlaveBench, UnroutedLinesAreAnEvent) {
    TimedSink sink;
    Scheduler sched;
    I2cBus bus;
    Stm32f0I2c i2c{"I2C2", sink, sched, bus, [](bool) {}, [] { return uint64_t{8'000'000}; }};
    I2cBenchMaster master{"I2C2", sched, sink, i2c, [] { return false; }};
    I2cMasterTransfer t;
    t.address = 0x42;
    t.read = 1;
    t.at = 5 * kUs;
    master.submit(t);
    sched.run_due(10 * kUs);
    ASSERT_FALSE(sink.timed.empty());
    EXPECT_EQ(sink.timed.back().second, "i2c_master I2C2 0x42 not made: SCL/SDA are not routed to the bus's I2C pins");
    EXPECT_TRUE(master.idle());
}
