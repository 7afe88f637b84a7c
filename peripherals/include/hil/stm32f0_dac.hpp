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
// Channel 2's fields in DAC_CR, DAC_SR and the dual registers are channel 1's, 16 bits up.
constexpr unsigned kChannelShift = 16;
constexpr Field chan(Field f, unsigned ch) {  // ch 0, 1
    f.shift += kChannelShift * ch;
    return f;
}
// DAC_CR (14.10.1), all rw, reset 0: channel 1's fields, then channel 2's
constexpr Field EN{0}, BOFF{1}, TEN{2}, TSEL{3, 3}, WAVE{6, 2}, MAMP{8, 4}, DMAEN{12}, DMAUDRIE{13};
constexpr Field kCrFields[] = {EN,          BOFF,          TEN,          TSEL,          WAVE,          MAMP,
                               DMAEN,       DMAUDRIE,      chan(EN, 1),  chan(BOFF, 1), chan(TEN, 1),  chan(TSEL, 1),
                               chan(WAVE, 1), chan(MAMP, 1), chan(DMAEN, 1), chan(DMAUDRIE, 1)};
constexpr auto kCrChannels = repeat<2>(Field{0, kChannelShift});  // each channel's half
constexpr auto kSwtrigrFields = repeat<2>(Field{0, 1, Access::w});  // DAC_SWTRIGR (14.10.2): SWTRIG1, SWTRIG2 w
// The data holding registers (14.10.3-14.10.11), rw, reset 0: a channel's 12 bits right- or
// left-aligned, or its 8 high bits; the dual registers hold channel 2's 16 bits up, 8 in DHR8RD
constexpr Field DHR12R{0, 12}, DHR12L{4, 12}, DHR8R{0, 8}, DHR8RD_2{8, 8};
constexpr Field kDhr12rFields[] = {DHR12R}, kDhr12lFields[] = {DHR12L}, kDhr8rFields[] = {DHR8R};
constexpr Field kDhr12rdFields[] = {DHR12R, chan(DHR12R, 1)}, kDhr12ldFields[] = {DHR12L, chan(DHR12L, 1)},
                kDhr8rdFields[] = {DHR8R, DHR8RD_2};
constexpr Field kDorFields[] = {{0, 12, Access::r}};  // DAC_DOR1, DAC_DOR2 (14.10.12-13): DACCxDOR[11:0] r
// DAC_SR (14.10.15), reset 0: DMAUDR1, DMAUDR2 rc_w1
constexpr Field DMAUDR{13, 1, Access::rc_w1}, kSrFields[] = {DMAUDR, chan(DMAUDR, 1)};
constexpr Reg kCr = reg("DAC_CR", CR, kCrFields), kSwtrigr = reg("DAC_SWTRIGR", SWTRIGR, kSwtrigrFields),
              kDhr12r1 = reg("DAC_DHR12R1", DHR12R1, kDhr12rFields), kDhr12l1 = reg("DAC_DHR12L1", DHR12L1, kDhr12lFields),
              kDhr8r1 = reg("DAC_DHR8R1", DHR8R1, kDhr8rFields), kDhr12r2 = reg("DAC_DHR12R2", DHR12R2, kDhr12rFields),
              kDhr12l2 = reg("DAC_DHR12L2", DHR12L2, kDhr12lFields), kDhr8r2 = reg("DAC_DHR8R2", DHR8R2, kDhr8rFields),
              kDhr12rd = reg("DAC_DHR12RD", DHR12RD, kDhr12rdFields), kDhr12ld = reg("DAC_DHR12LD", DHR12LD, kDhr12ldFields),
              kDhr8rd = reg("DAC_DHR8RD", DHR8RD, kDhr8rdFields), kDor1 = reg("DAC_DOR1", DOR1, kDorFields),
              kDor2 = reg("DAC_DOR2", DOR2, kDorFields), kSr = reg("DAC_SR", SR, kSrFields);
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
    uint32_t channel_cr(unsigned ch) const { return dac::kCrChannels[ch].get(cr_); }
    void trigger(unsigned ch, Time t);
    void load(unsigned ch, Time t);  // DHR (plus the wave generator) to DOR
    void set_dhr(unsigned ch, uint32_t v12, Time t);
    void update_irq();

    EventSink &sink_;
    IrqFn irq_;
    std::function<double()> vdda_;
    uint32_t cr_ = dac::kCr.reset(), sr_ = dac::kSr.reset();
    std::array<uint32_t, 2> dhr_{}, dor_{}, lfsr_{}, triangle_{};
    std::array<bool, 2> triangle_down_{}, dma_pending_{};
    bool irq_level_ = false;
};

}  // namespace hil
