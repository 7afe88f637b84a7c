// SPDX-License-Identifier: MIT
// STM32F0 DMA controller (DMA1, 7 channels on the STM32F07x), RM0091 section 10.
#pragma once
#include <array>

#include "hil/periph.hpp"

namespace hil {

namespace dma {
constexpr unsigned kChannels = 7;
enum Offset : uint32_t { ISR = 0x00, IFCR = 0x04, CCR1 = 0x08 };
constexpr uint32_t kChannelStride = 0x14;  // CCRx, CNDTRx, CPARx, CMARx, reserved
enum ChannelOffset : uint32_t { CCR = 0x0, CNDTR = 0x4, CPAR = 0x8, CMAR = 0xC };
// DMA_ISR (10.6.1): GIFx, TCIFx, HTIFx, TEIFx r, four bits a channel x = 1..7 (0-based here);
// DMA_IFCR (10.6.2): CGIFx, CTCIFx, CHTIFx, CTEIFx w, the same bits
constexpr auto kIsrFields = repeat<kChannels>(Field{0, 4, Access::r});
constexpr auto kIfcrFields = repeat<kChannels>(Field{0, 4, Access::w});
constexpr Field GIF{0}, TCIF{1}, HTIF{2}, TEIF{3};  // within a channel's four
// DMA_CCRx (10.6.3), all rw
constexpr Field EN{0}, TCIE{1}, HTIE{2}, TEIE{3}, DIR{4}, CIRC{5}, PINC{6}, MINC{7}, PSIZE{8, 2}, MSIZE{10, 2},
    PL{12, 2}, MEM2MEM{14};
constexpr Field kCcrFields[] = {EN, TCIE, HTIE, TEIE, DIR, CIRC, PINC, MINC, PSIZE, MSIZE, PL, MEM2MEM};
constexpr Field kCndtrFields[] = {{0, 16}};                      // DMA_CNDTRx (10.6.4): NDT[15:0] rw
constexpr Field kCparFields[] = {{0, 32}}, kCmarFields[] = {{0, 32}};  // DMA_CPARx, DMA_CMARx (10.6.5-10.6.6): PA, MA rw
constexpr Reg kIsr = reg("DMA_ISR", ISR, kIsrFields), kIfcr = reg("DMA_IFCR", IFCR, kIfcrFields),
              kCcr = reg("DMA_CCRx", CCR, kCcrFields), kCndtr = reg("DMA_CNDTRx", CNDTR, kCndtrFields),
              kCpar = reg("DMA_CPARx", CPAR, kCparFields), kCmar = reg("DMA_CMARx", CMAR, kCmarFields);
}  // namespace dma

// Who moves the data: peripheral registers through the chip's own bus, memory through the host.
struct DmaBus {
    std::function<bool(uint32_t addr, unsigned size, Time now, uint32_t &value)> read;
    std::function<bool(uint32_t addr, unsigned size, uint32_t value, Time now)> write;
};

class Stm32f0Dma : public BusBlock {
public:
    // irq(channel 0..6, level): the model ORs channels onto NVIC lines as the chip does.
    Stm32f0Dma(EventSink &sink, DmaBus bus, std::function<void(unsigned, bool)> irq);
    const char *name() const override { return "DMA1"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // Peripheral request lines per channel (RM0091 table 29), polled after every event.
    std::array<std::function<bool()>, dma::kChannels> request;
    // Serves every enabled channel whose request is active (a transfer takes no time here:
    // a few AHB cycles, well below the peripherals' byte times).
    void service(Time now);
    // A channel (0-based) made the last transfer of its count (DMA_EOT, as a peripheral sees it).
    std::function<void(unsigned ch)> on_end_of_transfer;

private:
    struct Channel {
        uint32_t ccr = dma::kCcr.reset(), cndtr = dma::kCndtr.reset(), cpar = dma::kCpar.reset(), cmar = dma::kCmar.reset();
        uint32_t reload = 0, pcur = 0, mcur = 0;  // programmed count; current addresses
    };
    bool transfer(unsigned ch, Time now);
    void update_irq(unsigned ch);

    EventSink &sink_;
    DmaBus bus_;
    std::function<void(unsigned, bool)> irq_;
    std::array<Channel, dma::kChannels> ch_{};
    uint32_t isr_ = dma::kIsr.reset();
    std::array<bool, dma::kChannels> level_{};
    bool serving_ = false;
};

}  // namespace hil
