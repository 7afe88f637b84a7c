// SPDX-License-Identifier: MIT
// STM32F0 USART (USART1/USART2) in asynchronous mode, RM0091 section 27.
#pragma once
#include <deque>
#include <functional>
#include <vector>

#include "hil/periph.hpp"

namespace hil {

namespace usart {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, CR3 = 0x08, BRR = 0x0C, GTPR = 0x10, RTOR = 0x14, RQR = 0x18,
    ISR = 0x1C, ICR = 0x20, RDR = 0x24, TDR = 0x28,
};
// USART_CR1 (27.8.1); DEDT/DEAT belong to the driver enable (DEM), not modelled.
constexpr Field UE{0}, UESM{1}, RE{2}, TE{3}, IDLEIE{4}, RXNEIE{5}, TCIE{6}, TXEIE{7}, PEIE{8}, PS{9},
    PCE{10}, WAKE{11}, M0{12}, MME{13}, CMIE{14}, OVER8{15}, DEDT{16, 5}, DEAT{21, 5}, RTOIE{26}, EOBIE{27}, M1{28};
// USART_CR2 (27.8.2)
constexpr Field ADDM7{4}, LBDL{5}, LBDIE{6}, LBCL{8}, CPHA{9}, CPOL{10}, CLKEN{11}, STOPBITS{12, 2}, LINEN{14},
    SWAP{15}, RXINV{16}, TXINV{17}, DATAINV{18}, MSBFIRST{19}, ABREN{20}, ABRMOD{21, 2}, RTOEN{23}, ADD{24, 8};
// USART_CR3 (27.8.3)
constexpr Field EIE{0}, IREN{1}, IRLP{2}, HDSEL{3}, NACK{4}, SCEN{5}, DMAR{6}, DMAT{7}, RTSE{8}, CTSE{9},
    CTSIE{10}, ONEBIT{11}, OVRDIS{12}, DDRE{13}, DEM{14}, DEP{15}, SCARCNT{17, 3}, WUS{20, 2}, WUFIE{22};
// USART_RTOR (27.8.6): BLEN is the smartcard block length.
constexpr Field RTO{0, 24}, BLEN{24, 8};
// USART_ISR (27.8.8) and USART_ICR (27.8.9; the clear bits sit at the flags' positions)
constexpr Field PE{0}, FE{1}, NF{2}, ORE{3}, IDLE{4}, RXNE{5}, TC{6}, TXE{7}, LBDF{8}, CTSIF{9}, CTS{10}, RTOF{11},
    EOBF{12}, ABRE{14}, ABRF{15}, BUSY{16}, CMF{17}, SBKF{18}, RWU{19}, WUF{20}, TEACK{21}, REACK{22};
// USART_RQR (27.8.7)
constexpr Field ABRRQ{0}, SBKRQ{1}, MMRQ{2}, RXFRQ{3}, TXFRQ{4};
// USART_TDR/RDR (27.8.10, 27.8.11): up to 9 bits.
constexpr Field DATA9{0, 9};
}  // namespace usart

// One asynchronous frame as a transmitter puts it on the wire, in the conventional
// notation (8E1: 8 data bits, then an even parity bit, one stop bit); the receiving USART
// decodes it with its own format, so a mismatch gives PE, FE or NF as it would on silicon.
struct UartFrame {
    enum class Parity { none, even, odd };
    uint16_t data = 0;             // the data bits, bit 0 the first sent unless msb_first
    unsigned data_bits = 8;        // 1..9, the parity bit not counted
    Parity parity = Parity::none;  // the parity bit after the data bits
    double stop_bits = 1.0;        // 0.5, 1, 1.5, 2
    bool inverted = false;         // the whole line inverted (TXINV): idle and stop low
    bool data_inverted = false;    // data and parity bits inverted (DATAINV)
    bool msb_first = false;        // data bits MSB first (MSBFIRST)
    unsigned break_bits = 0;       // nonzero: a break, this many bits low, then stop_bits high

    // The bit levels after the start bit's falling edge, one per bit time, before line
    // inversion: start, data, parity, then the whole stop bits (a half stop bit counts one).
    std::vector<uint8_t> wire_bits() const;
    // The frame's length in bit times, stop bits included.
    double bit_times() const;
};

// The parity bit that makes the count of ones in the low `bits` bits of v and the parity
// bit even (even parity) or odd (RM0091 27.5.2 "Parity control").
bool parity_bit(uint32_t v, unsigned bits, UartFrame::Parity p);

class Stm32f0Usart : public TimedBlock {
public:
    Stm32f0Usart(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> kernel_hz);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;  // a debugger reads RDR (RXNE stays set)
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // Baud rate from BRR and the kernel clock (RM0091 27.5.4); 0 when BRR is unset.
    double baud() const;
    // Time one frame (start, word, stop bits) takes on the wire; the parity bit is the
    // word's MSB (RM0091 27.5.2), so it adds no bit to the M-bit word.
    Time frame_time() const;
    // The frame this USART transmits for `word` (TDR) with its CR1/CR2 format.
    UartFrame tx_format(uint16_t word) const;
    // The bench's transmitter finished an 8N1 frame at `t` sent at `sender_baud` (RX pin).
    void receive(Time t, uint8_t byte, double sender_baud);
    // The same for any frame: the receiver samples its wire as RM0091 27.5.3 describes.
    void receive_frame(Time t, const UartFrame &frame, double sender_baud);
    // DMA requests (RM0091 27.5.15): TX while TXE with DMAT, RX while RXNE with DMAR.
    bool dma_tx_request() const { return usart::DMAT.on(cr3_) && !tdr_full_ && usart::UE.on(cr1_) && usart::TE.on(cr1_); }
    bool dma_rx_request() const { return usart::DMAR.on(cr3_) && rxne_; }
    // SWAP (27.8.2): TX and RX functions exchanged between their pins.
    bool swapped() const { return usart::SWAP.on(cr2_); }
    // The receiver listens on the pin the AF table names USARTx_TX: with SWAP, or in
    // half-duplex (27.5.13: one line, the TX pin), which SWAP in turn moves to the RX pin.
    bool receives_on_tx_pin() const { return usart::HDSEL.on(cr3_) != swapped(); }
    // Called when a data frame has left the TX pin (end of its stop bit) with its data bits,
    // the parity bit stripped (a 9-bit word's bit 8 is not in the byte); not for a break.
    std::function<void(Time, uint8_t)> on_transmit;
    // Called for every frame that left the TX pin, breaks included, as a receiver needs it.
    std::function<void(Time, const UartFrame &)> on_transmit_frame;

private:
    struct Decoded {
        bool started = false;  // a start bit was validated
        uint16_t word = 0;     // the M-bit word as RDR holds it, parity bit included
        uint16_t wire = 0;     // the word's bits in the order received (auto-baud patterns)
        bool pe = false, fe = false, nf = false, lbd = false;
    };
    void advance(Time now);
    void on_event(Time t) override;
    void update_irq();
    void schedule();
    void start_shift(Time t);
    void finish_frame(Time t);
    unsigned word_bits() const;
    double bit_time_s() const;
    Decoded decode(const UartFrame &f, double sender_baud, double receiver_baud, double *abr_bit_s) const;
    void receive_on_line(Time t, const UartFrame &frame, double sender_baud);
    void report_unmodelled(Time now, uint32_t offset, uint32_t v);

    uint32_t cr1_ = 0, cr2_ = 0, cr3_ = 0, brr_ = 0, gtpr_ = 0, rtor_ = 0;
    uint32_t flags_ = 0;  // PE/FE/NF/ORE/IDLE/LBDF/RTOF/ABRE/ABRF/CMF latched flags
    bool tdr_full_ = false, shifting_ = false, tc_ = true, rxne_ = false;
    bool break_pending_ = false, shifting_break_ = false;
    uint16_t tdr_ = 0, shift_ = 0, rdr_ = 0;
    Time shift_end_ = kNever;
    Time idle_at_ = kNever;  // IDLE due: one frame of idle line after the last reception
    Time rto_at_ = kNever;   // RTOF due: RTO bit times after the last stop bit
};

}  // namespace hil
