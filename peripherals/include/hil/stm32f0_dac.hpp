// SPDX-License-Identifier: MIT
// STM32F0 12-bit digital-to-analog converter (DAC, two channels on the STM32F07x),
// RM0091 section 14, with the output buffer's range of DS9826's DAC characteristics.
#pragma once
#include <array>

#include "hil/periph.hpp"

namespace hil {

namespace dac {
constexpr uint32_t kBase = 0x40007400u;  // RM0091 2.2.2, APB
enum Offset : uint32_t {
    CR = 0x00, SWTRIGR = 0x04, DHR12R1 = 0x08, DHR12L1 = 0x0C, DHR8R1 = 0x10, DHR12R2 = 0x14, DHR12L2 = 0x18,
    DHR8R2 = 0x1C, DHR12RD = 0x20, DHR12LD = 0x24, DHR8RD = 0x28, DOR1 = 0x2C, DOR2 = 0x30, SR = 0x34,
};
// DAC_CR (14.10.1), channel 1's fields; channel 2's are 16 bits up.
constexpr Field EN{0}, BOFF{1}, TEN{2}, TSEL{3, 3}, WAVE{6, 2}, MAMP{8, 4}, DMAEN{12}, DMAUDRIE{13};
constexpr unsigned kChannelShift = 16;
constexpr uint32_t kCrChannel = 0x3FFFu;
// DAC_SR (14.10.15): DMAUDR1, DMAUDR2 (rc_w1)
constexpr Field DMAUDR{13};
enum Wave : uint32_t { kNoWave = 0, kNoise = 1, kTriangle = 2 };
constexpr unsigned kSoftwareTrigger = 7;  // TSEL 111 (14.10.1)
// DS9826, DAC characteristics: with the output buffer on, the output reaches 0.2 V to VDDA - 0.2 V.
constexpr double kBufferHeadroomV = 0.2;
}  // namespace dac

class Stm32f0Dac : public BusBlock {
public:
    // irq: the TIM6_DAC line (the DMA underrun interrupts); vdda: VREF+.
    Stm32f0Dac(EventSink &sink, IrqFn irq, std::function<double()> vdda);
    const char *name() const override { return "DAC"; }
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;

    // Trigger TSEL = trg (0..6; 7 is SWTRIGR) of a timer or EXTI 9, pulsed at t (14.5.3).
    void external_trigger(unsigned trg, Time t);
    bool listens_to(unsigned trg) const;
    std::function<void(Time)> on_listening_changed;
    // DMA request of channel ch (0, 1): a trigger with DMAEN asks for the next DHR (14.6).
    bool dma_request(unsigned ch) const { return dma_pending_[ch]; }
    void dma_acknowledge(unsigned ch) { dma_pending_[ch] = false; }
    // The voltage on DAC_OUTx (PA4, PA5) while channel ch is enabled; NaN when it is not.
    double output_v(unsigned ch) const;
    uint32_t dor(unsigned ch) const { return dor_[ch]; }
    // A channel's output changed (what a scope on the pin sees).
    std::function<void(Time, unsigned ch, double volts)> on_output;

private:
    uint32_t channel_cr(unsigned ch) const { return (cr_ >> (dac::kChannelShift * ch)) & dac::kCrChannel; }
    void trigger(unsigned ch, Time t);
    void load(unsigned ch, Time t);  // DHR (plus the wave generator) to DOR
    void set_dhr(unsigned ch, uint32_t v12, Time t);
    void update_irq();

    EventSink &sink_;
    IrqFn irq_;
    std::function<double()> vdda_;
    uint32_t cr_ = 0, sr_ = 0;
    std::array<uint32_t, 2> dhr_{}, dor_{}, lfsr_{}, triangle_{};
    std::array<bool, 2> triangle_down_{}, dma_pending_{};
    bool irq_level_ = false;
};

}  // namespace hil
