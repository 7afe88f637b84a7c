// SPDX-License-Identifier: MIT
// USART frame formats per RM0091 27.5: word length and parity (27.5.2), 9-bit TDR/RDR,
// frame time, the receiver's sampling and its errors (27.5.3, 27.5.5), idle line,
// receiver timeout and character match (27.8.2, 27.8.6, 27.8.8), auto-baud (27.5.6),
// LIN break (27.5.10) and half-duplex (27.5.13). Where two USARTs talk, one model's
// transmitter feeds the other's receiver, so the sender's wire is not the receiver's picture.
#include <gtest/gtest.h>

#include "hil/stm32f0_usart.hpp"
#include "test_sink.hpp"

using namespace hil;
using namespace hil::usart;

namespace {
constexpr uint64_t kHz = 48'000'000;
constexpr uint32_t kBrr115200 = 417;  // 48 MHz / 417 = 115108 baud
constexpr double kBitNs = 1e9 * kBrr115200 / kHz;  // 8687.5 ns

struct FramesTest : ::testing::Test {
    TestSink sink;
    Scheduler sched;
    bool irq = false;
    Stm32f0Usart u{"USART2", sink, sched, [this](bool l) { irq = l; }, [] { return kHz; }};
    std::vector<std::pair<Time, UartFrame>> frames;
    std::vector<uint8_t> bytes;
    void SetUp() override {
        u.on_transmit = [this](Time, uint8_t b) { bytes.push_back(b); };
        u.on_transmit_frame = [this](Time t, const UartFrame &f) { frames.push_back({t, f}); };
    }
    // BRR and the format while UE = 0, then UE (RM0091 27.5.2).
    void configure(Stm32f0Usart &x, uint32_t cr1, uint32_t cr2 = 0, uint32_t cr3 = 0, uint32_t brr = kBrr115200) {
        x.write(CR1, 4, 0, 0);
        x.write(BRR, 4, brr, 0);
        x.write(CR2, 4, cr2, 0);
        x.write(CR3, 4, cr3, 0);
        x.write(CR1, 4, cr1, 0);
        x.write(CR1, 4, cr1 | UE.bit(), 0);
    }
    UartFrame frame(uint16_t data, unsigned bits = 8, UartFrame::Parity p = UartFrame::Parity::none, double stop = 1) {
        UartFrame f;
        f.data = data;
        f.data_bits = bits;
        f.parity = p;
        f.stop_bits = stop;
        return f;
    }
    double baud() const { return static_cast<double>(kHz) / kBrr115200; }
};
constexpr uint32_t kRxTx = RE.bit() | TE.bit();
}  // namespace

// RM0091 27.5.2 "Even parity": the parity bit makes the count of ones even (0x55 has four
// ones: parity 0; 0x01 one: parity 1); odd parity is the complement.
TEST(UartParity, CatalogueExamples) {
    EXPECT_FALSE(parity_bit(0x55, 8, UartFrame::Parity::even));
    EXPECT_TRUE(parity_bit(0x01, 8, UartFrame::Parity::even));
    EXPECT_TRUE(parity_bit(0x55, 8, UartFrame::Parity::odd));
    EXPECT_FALSE(parity_bit(0x01, 8, UartFrame::Parity::odd));
    EXPECT_FALSE(parity_bit(0x34, 7, UartFrame::Parity::odd)) << "0110100: three ones, odd already";
}

// 27.5.2: with PCE the MSB of the word is the parity bit; 0x01 in 8E1 (M = 9 bits) leaves
// the wire as start, 1000 0000, parity 1, stop; TDR's bit 8 is replaced by the parity.
TEST_F(FramesTest, EvenParityBitOnTheWire) {
    configure(u, kRxTx | M0.bit() | PCE.bit());
    u.write(TDR, 4, 0x101, 0);
    sched.run_due(1'000'000);
    ASSERT_EQ(frames.size(), 1u);
    const std::vector<uint8_t> expected{0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1};
    EXPECT_EQ(frames[0].second.wire_bits(), expected);
    ASSERT_EQ(bytes.size(), 1u);
    EXPECT_EQ(bytes[0], 0x01) << "on_transmit (uartN_tx.tsv) has the data bits, parity stripped";
}

// 27.8.10/11: TDR and RDR are 9 bits wide with M = 01; USART2's 9N1 frame into USART1.
TEST_F(FramesTest, NineBitWordThroughTdrAndRdr) {
    Stm32f0Usart rx{"USART1", sink, sched, [](bool) {}, [] { return kHz; }};
    configure(u, kRxTx | M0.bit());
    configure(rx, kRxTx | M0.bit());
    u.on_transmit_frame = [&](Time t, const UartFrame &f) { rx.receive_frame(t, f, u.baud()); };
    u.write(TDR, 4, 0x1A5, 0);
    sched.run_due(1'000'000);
    EXPECT_EQ(rx.read(RDR, 4, 1'000'000), 0x1A5u);
    EXPECT_EQ(rx.read(ISR, 4, 1'000'000) & (PE.bit() | FE.bit() | NF.bit()), 0u);
}

// Frame time at BRR 417 from 48 MHz, bits counted by hand: 7E1 is M = 8 with PCE
// (start + 7 data + parity + stop = 10), 8E1 is M = 9 with PCE (11), 9N2 M = 9 with
// STOP = 10 (12); TC rises that long after the TDR write.
TEST_F(FramesTest, FrameTimeCountsEveryBit) {
    struct Case {
        uint32_t cr1, cr2;
        double bits;
    };
    const Case cases[] = {{PCE.bit(), 0, 10}, {M0.bit() | PCE.bit(), 0, 11}, {M0.bit(), STOPBITS.put(0, 2), 12}};
    for (const Case &c : cases) {
        configure(u, kRxTx | c.cr1, c.cr2);
        EXPECT_NEAR(static_cast<double>(u.frame_time()), c.bits * kBitNs, 1.0) << c.bits << " bits";
        const Time t0 = 10'000'000;
        u.write(TDR, 4, 0x55, t0);
        const Time end = t0 + static_cast<Time>(c.bits * kBitNs);
        EXPECT_FALSE(TC.on(u.read(ISR, 4, end - 50)));
        EXPECT_TRUE(TC.on(u.read(ISR, 4, end + 50)));
    }
}

// 27.5.3: a receiver expecting even parity given an odd-parity frame sets PE (and with
// PEIE the interrupt); the same frame with even parity is clean. RDR's MSB is the parity bit.
TEST_F(FramesTest, ParityMismatchIsPe) {
    configure(u, kRxTx | M0.bit() | PCE.bit() | PEIE.bit());
    u.receive_frame(100'000, frame(0x01, 8, UartFrame::Parity::even), baud());
    EXPECT_FALSE(PE.on(u.read(ISR, 4, 100'000)));
    EXPECT_EQ(u.read(RDR, 4, 100'000), 0x101u) << "parity bit 1 in RDR bit 8";
    EXPECT_FALSE(irq);
    u.receive_frame(300'000, frame(0x01, 8, UartFrame::Parity::odd), baud());
    EXPECT_TRUE(PE.on(u.read(ISR, 4, 300'000)));
    EXPECT_TRUE(irq);
    u.write(ICR, 4, PE.bit(), 300'000);
    EXPECT_FALSE(PE.on(u.read(ISR, 4, 300'000)));
}

// An 8N1 sender into an 8E1 receiver: the receiver takes the stop bit as parity and then
// samples the idle line as its stop bit: 0x01 gives PE (parity 1 expected, 1 seen: no);
// a 7-bit 0x00 sender into 8N1: the stop bit lands in bit 7, the idle line is the stop.
TEST_F(FramesTest, FormatMismatchAsOnTheWire) {
    configure(u, kRxTx | M0.bit() | PCE.bit());
    u.receive_frame(100'000, frame(0x03), baud());  // parity of 0x03 is 0, the wire gives 1
    EXPECT_TRUE(PE.on(u.read(ISR, 4, 100'000)));
    EXPECT_FALSE(FE.on(u.read(ISR, 4, 100'000)));
    u.read(RDR, 4, 100'000);
    configure(u, kRxTx);
    u.receive_frame(300'000, frame(0x00, 7), baud());
    EXPECT_EQ(u.read(RDR, 4, 300'000), 0x80u);
}

// 27.5.5: sampled at the 8th..10th sixteenths, a sender 3 % slow is read cleanly, one
// 5.2 % slow puts one of the stop bit's three samples in bit 7 (NF, data intact), one
// 8 % slow has the stop bit sampled in bit 7 (FE).
TEST_F(FramesTest, BaudMismatchGivesNoiseThenFramingError) {
    configure(u, kRxTx);
    u.receive_frame(200'000, frame(0x55), baud() * 0.97);
    EXPECT_EQ(u.read(ISR, 4, 200'000) & (NF.bit() | FE.bit()), 0u);
    EXPECT_EQ(u.read(RDR, 4, 200'000), 0x55u);
    u.receive_frame(400'000, frame(0x55), baud() * 0.948);
    uint32_t isr = u.read(ISR, 4, 400'000);
    EXPECT_TRUE(NF.on(isr));
    EXPECT_FALSE(FE.on(isr));
    EXPECT_EQ(u.read(RDR, 4, 400'000), 0x55u);
    u.write(ICR, 4, NF.bit(), 400'000);
    u.receive_frame(600'000, frame(0x55), baud() * 0.92);
    isr = u.read(ISR, 4, 600'000);
    EXPECT_TRUE(FE.on(isr));
    configure(u, kRxTx, 0, ONEBIT.bit());
    u.receive_frame(200'000, frame(0x55), baud() * 0.948);
    EXPECT_FALSE(NF.on(u.read(ISR, 4, 200'000))) << "ONEBIT: one sample, no noise detection";
}

// TXINV on the sender with RXINV on the receiver, MSBFIRST and DATAINV on both: the word
// arrives; an inverted line into a receiver that does not invert it is a framing error.
TEST_F(FramesTest, InversionsAndBitOrder) {
    Stm32f0Usart rx{"USART1", sink, sched, [](bool) {}, [] { return kHz; }};
    const uint32_t cr2 = TXINV.bit() | RXINV.bit() | MSBFIRST.bit() | DATAINV.bit();
    configure(u, kRxTx, cr2);
    configure(rx, kRxTx, cr2);
    u.on_transmit_frame = [&](Time t, const UartFrame &f) { rx.receive_frame(t, f, u.baud()); };
    u.write(TDR, 4, 0x3C, 0);
    sched.run_due(1'000'000);
    EXPECT_EQ(rx.read(RDR, 4, 1'000'000), 0x3Cu);
    EXPECT_EQ(frames.size(), 0u) << "the hook was replaced";
    configure(rx, kRxTx, MSBFIRST.bit() | DATAINV.bit());
    u.write(TDR, 4, 0x3C, 2'000'000);
    sched.run_due(3'000'000);
    EXPECT_TRUE(FE.on(rx.read(ISR, 4, 3'000'000)));
}

// 27.8.6/27.8.8: RTOF rises RTO bit times after the last stop bit, with RTOIE the line.
TEST_F(FramesTest, ReceiverTimeoutAfterRtoBitTimes) {
    configure(u, RE.bit() | RTOIE.bit(), RTOEN.bit());
    u.write(RTOR, 4, 20, 0);
    const Time t = 1'000'000;
    u.receive_frame(t, frame('a'), baud());
    u.read(RDR, 4, t);
    EXPECT_FALSE(RTOF.on(u.read(ISR, 4, t + static_cast<Time>(19.5 * kBitNs))));
    EXPECT_FALSE(irq);
    sched.run_due(t + static_cast<Time>(20.5 * kBitNs));
    EXPECT_TRUE(irq) << "RTOIE: the scheduler raised the line at RTO bit times";
    EXPECT_TRUE(RTOF.on(u.read(ISR, 4, t + static_cast<Time>(20.5 * kBitNs))));
    u.write(ICR, 4, RTOF.bit(), t + static_cast<Time>(21 * kBitNs));
    EXPECT_FALSE(irq);
    // A character before the timeout restarts it.
    u.receive_frame(t + 1'000'000, frame('b'), baud());
    u.receive_frame(t + 1'000'000 + static_cast<Time>(15 * kBitNs), frame('c'), baud());
    EXPECT_FALSE(RTOF.on(u.read(ISR, 4, t + 1'000'000 + static_cast<Time>(30 * kBitNs))));
    EXPECT_TRUE(RTOF.on(u.read(ISR, 4, t + 1'000'000 + static_cast<Time>(36 * kBitNs))));
}

// 27.8.2 ADD: the received character equal to ADD[7:0] sets CMF (CMIE: the line); IDLE
// rises one frame of idle line after the last reception.
TEST_F(FramesTest, CharacterMatchAndIdleLine) {
    configure(u, RE.bit() | CMIE.bit(), ADD.put(0, '\r'));
    u.receive_frame(100'000, frame('a'), baud());
    EXPECT_FALSE(CMF.on(u.read(ISR, 4, 100'000)));
    u.read(RDR, 4, 100'000);
    EXPECT_FALSE(irq);
    u.receive_frame(200'000, frame('\r'), baud());
    EXPECT_TRUE(CMF.on(u.read(ISR, 4, 200'000)));
    EXPECT_TRUE(irq);
    u.write(ICR, 4, CMF.bit(), 200'000);
    EXPECT_FALSE(CMF.on(u.read(ISR, 4, 200'000)));
    EXPECT_FALSE(IDLE.on(u.read(ISR, 4, 200'000 + static_cast<Time>(9.5 * kBitNs))));
    EXPECT_TRUE(IDLE.on(u.read(ISR, 4, 200'000 + static_cast<Time>(10.5 * kBitNs))));
}

// 27.5.6 auto-baud from 48 MHz on a 115200 sender (416.67 kernel clocks a bit): mode 3 on
// 0x55 and mode 2 on 0x7F time eight bits, mode 0 the start bit; BRR within one count of
// the exact value, ABRF set and the character received at the measured rate.
TEST_F(FramesTest, AutoBaudMeasuresBrr) {
    const double sender = 115200;
    const double exact = kHz / sender;
    struct Case {
        unsigned mode;
        uint8_t ch;
    };
    for (const Case c : {Case{3, 0x55}, Case{2, 0x7F}, Case{0, 0x55}, Case{1, 0x55}}) {
        configure(u, RE.bit(), ABREN.bit() | ABRMOD.put(0, c.mode), 0, 16);
        u.receive_frame(1'000'000, frame(c.ch), sender);
        const uint32_t isr = u.read(ISR, 4, 1'000'000);
        EXPECT_TRUE(ABRF.on(isr)) << "mode " << c.mode;
        EXPECT_FALSE(ABRE.on(isr)) << "mode " << c.mode;
        EXPECT_NEAR(static_cast<double>(u.read(BRR, 4, 1'000'000)), exact, 1.0) << "mode " << c.mode;
        EXPECT_EQ(u.read(RDR, 4, 1'000'000), c.ch) << "mode " << c.mode;
        u.receive_frame(2'000'000, frame('z'), sender);
        EXPECT_EQ(u.read(RDR, 4, 2'000'000), static_cast<uint32_t>('z')) << "later characters at the new BRR";
    }
    // OVER8: BRR[2:0] is USARTDIV[3:0] >> 1 (27.5.4).
    configure(u, RE.bit() | OVER8.bit(), ABREN.bit() | ABRMOD.put(0, 3), 0, 16);
    u.receive_frame(1'000'000, frame(0x55), sender);
    EXPECT_NEAR(u.baud(), sender, sender * 2 / (2 * exact));
}

// 0xF8 starts with three zero bits after the start bit: mode 2 (0x7F) finds no falling edge
// where bit 7 should start and sets ABRE; mode 0 times start + three bits as one bit, the
// misreading 27.5.6 warns of for characters not starting with a 1.
TEST_F(FramesTest, AutoBaudOnWrongCharacter) {
    configure(u, RE.bit(), ABREN.bit() | ABRMOD.put(0, 2), 0, 16);
    u.receive_frame(1'000'000, frame(0xF8), 115200);
    uint32_t isr = u.read(ISR, 4, 1'000'000);
    EXPECT_TRUE(ABRF.on(isr));
    EXPECT_TRUE(ABRE.on(isr));
    EXPECT_EQ(u.read(BRR, 4, 1'000'000), 16u) << "BRR kept";
    EXPECT_FALSE(RXNE.on(isr));
    u.write(RQR, 4, ABRRQ.bit(), 1'000'000);
    EXPECT_FALSE(ABRF.on(u.read(ISR, 4, 1'000'000)));
    configure(u, RE.bit(), ABREN.bit() | ABRMOD.put(0, 0), 0, 16);
    u.receive_frame(1'000'000, frame(0xF8), 115200);
    EXPECT_NEAR(static_cast<double>(u.read(BRR, 4, 1'000'000)), 4 * kHz / 115200.0, 1.0);
}

// 27.5.10: LBDL 0 detects a break of 10 low bits, LBDL 1 of 11; a 13-bit break is also a
// character 0x00 with its stop bit low (FE); 0x00 in 8N1 (nine low bits) is no break.
TEST_F(FramesTest, LinBreakDetection10And11Bits) {
    const auto brk = [](unsigned low) {
        UartFrame f;
        f.break_bits = low;
        f.stop_bits = 2;
        return f;
    };
    configure(u, RE.bit(), LINEN.bit() | LBDIE.bit());
    u.receive_frame(100'000, frame(0x00), baud());
    EXPECT_FALSE(LBDF.on(u.read(ISR, 4, 100'000)));
    u.read(RDR, 4, 100'000);
    u.receive_frame(400'000, brk(10), baud());
    EXPECT_TRUE(LBDF.on(u.read(ISR, 4, 400'000)));
    EXPECT_TRUE(irq);
    configure(u, RE.bit(), LINEN.bit() | LBDL.bit());
    u.receive_frame(400'000, brk(10), baud());
    EXPECT_FALSE(LBDF.on(u.read(ISR, 4, 400'000)));
    u.read(RDR, 4, 400'000);
    u.receive_frame(800'000, brk(11), baud());
    EXPECT_TRUE(LBDF.on(u.read(ISR, 4, 800'000)));
    u.read(RDR, 4, 800'000);
    u.write(ICR, 4, LBDF.bit() | FE.bit(), 800'000);
    u.receive_frame(1'200'000, brk(13), baud());
    const uint32_t isr = u.read(ISR, 4, 1'200'000);
    EXPECT_TRUE(LBDF.on(isr));
    EXPECT_TRUE(FE.on(isr));
    EXPECT_EQ(u.read(RDR, 4, 1'200'000), 0u);
}

// 27.5.10: SBKRQ in LIN mode sends 13 low bits and two high ones; SBKF while it goes, the
// break after the character being sent. USART1 in LIN mode with LBDL 1 detects it.
TEST_F(FramesTest, SendBreakInLinMode) {
    Stm32f0Usart rx{"USART1", sink, sched, [](bool) {}, [] { return kHz; }};
    configure(u, kRxTx, LINEN.bit());
    configure(rx, RE.bit(), LINEN.bit() | LBDL.bit());
    u.on_transmit_frame = [&](Time t, const UartFrame &f) {
        frames.push_back({t, f});
        rx.receive_frame(t, f, u.baud());
    };
    u.write(TDR, 4, 'x', 0);
    u.write(RQR, 4, SBKRQ.bit(), 0);
    EXPECT_TRUE(SBKF.on(u.read(ISR, 4, 0)));
    sched.run_due(10'000'000);
    EXPECT_FALSE(SBKF.on(u.read(ISR, 4, 10'000'000)));
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[1].second.break_bits, 13u);
    EXPECT_NEAR(static_cast<double>(frames[1].first - frames[0].first), 15 * kBitNs, 2.0);
    EXPECT_EQ(bytes.size(), 1u) << "a break is not a byte in uartN_tx.tsv";
    const uint32_t isr = rx.read(ISR, 4, 10'000'000);
    EXPECT_TRUE(LBDF.on(isr));
    EXPECT_TRUE(FE.on(isr));
}

// 27.5.13: in half-duplex the receiver listens on the TX line: what is sent is received.
TEST_F(FramesTest, HalfDuplexEcho) {
    configure(u, kRxTx | M0.bit() | PCE.bit(), 0, HDSEL.bit());
    EXPECT_TRUE(u.receives_on_tx_pin());
    u.write(TDR, 4, 0x5A, 0);
    EXPECT_FALSE(RXNE.on(u.read(ISR, 4, 0)));
    sched.run_due(1'000'000);
    const uint32_t isr = u.read(ISR, 4, 1'000'000);
    EXPECT_TRUE(RXNE.on(isr));
    EXPECT_FALSE(PE.on(isr));
    EXPECT_EQ(u.read(RDR, 4, 1'000'000) & 0xFFu, 0x5Au);
    configure(u, kRxTx, SWAP.bit());
    EXPECT_TRUE(u.swapped());
    EXPECT_TRUE(u.receives_on_tx_pin());
}

// What the model lacks is reported once per write that turns it on, not ignored.
TEST_F(FramesTest, UnmodelledFeaturesAreReported) {
    configure(u, kRxTx);
    EXPECT_TRUE(sink.gaps.empty());
    u.write(CR3, 4, SCEN.bit(), 0);
    u.write(CR3, 4, IREN.bit() | CTSE.bit(), 0);
    u.write(CR1, 4, 0, 0);
    u.write(CR2, 4, CLKEN.bit(), 0);
    ASSERT_EQ(sink.gaps.size(), 3u);
    EXPECT_NE(sink.gaps[0].find("smartcard"), std::string::npos) << sink.gaps[0];
    EXPECT_NE(sink.gaps[1].find("IrDA"), std::string::npos) << sink.gaps[1];
    EXPECT_NE(sink.gaps[1].find("modem"), std::string::npos) << sink.gaps[1];
    EXPECT_NE(sink.gaps[2].find("CLKEN"), std::string::npos) << sink.gaps[2];
    EXPECT_TRUE(sink.errors.empty());
}

// The link and the case inputs send 8N1 at the bench's baud into a USART whose BRR rounds
// it (BRR 35 at 8 MHz for 230400 is 0.8 % slow, 208 at 48 MHz 0.16 % fast): every byte
// arrives as sent with no error flag, as under the old rule (no error within 3 %), so
// the flight firmware's bundles do not change.
TEST_F(FramesTest, Link8n1WithinBrrRoundingIsUnchanged) {
    for (const double mismatch : {-0.02, -0.008, 0.0, 0.0016, 0.02}) {
        configure(u, RE.bit());
        for (unsigned b = 0; b < 256; ++b) {
            const Time t = 1'000'000 + static_cast<Time>(b) * 200'000;
            u.receive(t, static_cast<uint8_t>(b), baud() * (1.0 + mismatch));
            const uint32_t isr = u.read(ISR, 4, t);
            ASSERT_EQ(isr & (PE.bit() | FE.bit() | NF.bit() | ORE.bit()), 0u) << "byte " << b << " at " << mismatch;
            ASSERT_EQ(u.read(RDR, 4, t), b) << "at " << mismatch;
        }
    }
}
