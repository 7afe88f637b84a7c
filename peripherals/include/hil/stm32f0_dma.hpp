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
// DMA_CCRx (10.6.3)
constexpr Field EN{0}, TCIE{1}, HTIE{2}, TEIE{3}, DIR{4}, CIRC{5}, PINC{6}, MINC{7}, PSIZE{8, 2}, MSIZE{10, 2},
    PL{12, 2}, MEM2MEM{14};
// DMA_ISR per channel x (0-based): GIF, TCIF, HTIF, TEIF at 4x .. 4x+3 (10.6.1)
constexpr uint32_t kGif = 1, kTcif = 2, kHtif = 4, kTeif = 8;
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
        uint32_t ccr = 0, cndtr = 0, cpar = 0, cmar = 0;
        uint32_t reload = 0, pcur = 0, mcur = 0;  // programmed count; current addresses
    };
    bool transfer(unsigned ch, Time now);
    void update_irq(unsigned ch);

    EventSink &sink_;
    DmaBus bus_;
    std::function<void(unsigned, bool)> irq_;
    std::array<Channel, dma::kChannels> ch_{};
    uint32_t isr_ = 0;
    std::array<bool, dma::kChannels> level_{};
    bool serving_ = false;
};

}  // namespace hil
