// SPDX-License-Identifier: MIT
// STM32F072RB peripheral composition: one address/IRQ/clock-enable table;
// every known but unmodelled block reports each access as the bench's gap (the
// blocks the bench leaves out, once for the block); addresses that decode to
// nothing, and blocks whose clock is off, are the firmware's mistakes.
// RM0091 2.2.2 (memory map), 6.4.6-6.4.8 (enables).
#include "hil/stm32f072.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace hil {

namespace {
// Every modelled block once: its base (RM0091 2.2.2 table 1), its own NVIC line (table 37;
// kNoLine: none, or shared as the DMA's), and its RCC enable bit (6.4.6-6.4.8). The reset
// bit of a block is its enable bit in the same bus's RSTR (6.4.4, 6.4.5, 6.4.10); `resets`
// says whether there is one (the AHB has reset bits for the GPIO ports only).
enum class Bus { none, ahb, apb1, apb2 };
constexpr unsigned kNoLine = ~0u;
struct BlockInfo {
    const char *name;
    uint32_t base;
    unsigned irq;
    Bus bus;
    unsigned enable_bit;
    bool resets;
};
constexpr BlockInfo kBlocks[] = {
    {"TIM2", 0x40000000, kIrqTim2, Bus::apb1, 0, true},       {"TIM3", 0x40000400, kIrqTim3, Bus::apb1, 1, true},
    {"TIM14", 0x40002000, kIrqTim14, Bus::apb1, 8, true},     {"WWDG", 0x40002C00, kIrqWwdg, Bus::apb1, 11, true},
    {"IWDG", 0x40003000, kNoLine, Bus::none, 0, false},        {"SPI2", 0x40003800, kIrqSpi2, Bus::apb1, 14, true},
    {"USART2", 0x40004400, kIrqUsart2, Bus::apb1, 17, true},  {"I2C1", 0x40005400, kIrqI2c1, Bus::apb1, 21, true},
    {"I2C2", 0x40005800, kIrqI2c2, Bus::apb1, 22, true},      {"SYSCFG", 0x40010000, kNoLine, Bus::apb2, 0, true},
    {"EXTI", 0x40010400, kNoLine, Bus::none, 0, false},        {"TIM1", 0x40012C00, kIrqTim1BrkUp, Bus::apb2, 11, true},
    {"SPI1", 0x40013000, kIrqSpi1, Bus::apb2, 12, true},      {"USART1", 0x40013800, kIrqUsart1, Bus::apb2, 14, true},
    {"TIM15", 0x40014000, kIrqTim15, Bus::apb2, 16, true},    {"TIM16", 0x40014400, kIrqTim16, Bus::apb2, 17, true},
    {"TIM17", 0x40014800, kIrqTim17, Bus::apb2, 18, true},    {"DMA1", 0x40020000, kNoLine, Bus::ahb, 0, false},
    {"ADC", adc::kBase, kIrqAdcComp, Bus::apb2, 9, true},    {"TIM6", 0x40001000, kIrqTim6Dac, Bus::apb1, 4, true},
    {"TIM7", 0x40001400, kIrqTim7, Bus::apb1, 5, true},    {"DAC", dac::kBase, kIrqTim6Dac, Bus::apb1, 29, true},
    {"RCC", 0x40021000, kIrqRccCrs, Bus::none, 0, false},      {"FLASH", 0x40022000, kIrqFlash, Bus::none, 0, false},
    {"CRC", crc::kBase, kNoLine, Bus::ahb, 6, false},          {"GPIOA", 0x48000000, kNoLine, Bus::ahb, 17, true},
    {"GPIOB", 0x48000400, kNoLine, Bus::ahb, 18, true},       {"GPIOC", 0x48000800, kNoLine, Bus::ahb, 19, true},
    {"GPIOD", 0x48000C00, kNoLine, Bus::ahb, 20, true},       {"GPIOE", 0x48001000, kNoLine, Bus::ahb, 21, true},
    {"GPIOF", 0x48001400, kNoLine, Bus::ahb, 22, true},
    // PWR: APB1ENR.PWREN, APB1RSTR.PWRRST (bit 28). The RTC has no enable of its own (its APB
    // interface is always clocked) and reaches NVIC line 2 through EXTI lines 17, 19, 20.
    {"PWR", pwr::kBase, kNoLine, Bus::apb1, 28, true},       {"RTC", rtc::kBase, kNoLine, Bus::none, 0, false},
};
constexpr const BlockInfo &info(const char *name) {
    for (const BlockInfo &b : kBlocks) {
        const char *a = b.name, *c = name;
        while (*a && *a == *c) ++a, ++c;
        if (*a == *c) return b;
    }
    throw std::logic_error(std::string("no block ") + name);  // a misspelt name fails at start-up, in every test
}
constexpr uint32_t base(const char *name) { return info(name).base; }
constexpr unsigned irq(const char *name) { return info(name).irq; }
// The DMA channel groups' lines (table 37): channel 1, channels 2-3, channels 4-7.
constexpr unsigned kDmaLines[] = {kIrqDma1Ch1, kIrqDma1Ch2_3, kIrqDma1Ch4_7};

constexpr uint32_t kDbgmcuBase = 0x40015800u;
constexpr uint32_t kUidBase = 0x1FFFF7ACu;
constexpr uint32_t kFlashSizeAddr = 0x1FFFF7CCu;

struct KnownBlock {
    uint32_t base;
    const char *name;
};
// Blocks of the STM32F072 that the models do not implement yet (RM0091 table 1).
constexpr KnownBlock kUnmodelled[] = {
    {0x40004800, "USART3"}, {0x40004C00, "USART4"},
    {0x40005C00, "USB"}, {0x40006000, "USB_SRAM"}, {0x40006400, "CAN"}, {0x40006C00, "CRS"},
    {0x40007800, "CEC"},
    {0x40024000, "TSC"},
};

// Blocks the bench leaves out (issue 14: USB, CAN, CEC, TSC may stay unmodelled): each is
// reported once for the whole block, not once per access.
constexpr const char *kLeftOut[] = {"USB", "USB_SRAM", "CAN", "CEC", "TSC"};

// The timer channels' pins of the STM32F072RB (LQFP64), DS9826 table 14 (port A) and 15 (port B),
// ports C and D from the same tables: {port, pin, AF, timer, signal}. TIM2_CH1_ETR is one pin
// function, CH1 and ETR at once.
constexpr unsigned kA = 0, kB = 1, kC = 2, kD = 3;
const Stm32f072::TimerPin kTimerPins[] = {
    {kA, 0, 2, 2, "CH1"},   {kA, 0, 2, 2, "ETR"},   {kA, 1, 2, 2, "CH2"},   {kA, 2, 0, 15, "CH1"},
    {kA, 2, 2, 2, "CH3"},   {kA, 3, 0, 15, "CH2"},  {kA, 3, 2, 2, "CH4"},   {kA, 4, 4, 14, "CH1"},
    {kA, 5, 2, 2, "CH1"},   {kA, 5, 2, 2, "ETR"},   {kA, 6, 1, 3, "CH1"},   {kA, 6, 2, 1, "BKIN"},
    {kA, 6, 5, 16, "CH1"},  {kA, 7, 1, 3, "CH2"},   {kA, 7, 4, 14, "CH1"},  {kA, 7, 5, 17, "CH1"},
    {kA, 8, 2, 1, "CH1"},   {kA, 9, 0, 15, "BKIN"}, {kA, 9, 2, 1, "CH2"},   {kA, 10, 0, 17, "BKIN"},
    {kA, 10, 2, 1, "CH3"},  {kA, 11, 2, 1, "CH4"},  {kA, 12, 2, 1, "ETR"},  {kA, 15, 2, 2, "CH1"},
    {kA, 15, 2, 2, "ETR"},  {kB, 0, 1, 3, "CH3"},   {kB, 1, 0, 14, "CH1"},  {kB, 1, 1, 3, "CH4"},
    {kB, 3, 2, 2, "CH2"},   {kB, 4, 1, 3, "CH1"},   {kB, 4, 5, 17, "BKIN"}, {kB, 5, 1, 3, "CH2"},
    {kB, 5, 2, 16, "BKIN"}, {kB, 8, 2, 16, "CH1"},  {kB, 9, 2, 17, "CH1"},  {kB, 10, 2, 2, "CH3"},
    {kB, 11, 2, 2, "CH4"},  {kB, 12, 2, 1, "BKIN"}, {kB, 12, 5, 15, "BKIN"}, {kB, 14, 1, 15, "CH1"},
    {kB, 15, 1, 15, "CH2"}, {kC, 6, 0, 3, "CH1"},   {kC, 7, 0, 3, "CH2"},   {kC, 8, 0, 3, "CH3"},
    {kC, 9, 0, 3, "CH4"},   {kD, 2, 0, 3, "ETR"},
    // the complementary outputs (outputs only)
    {kA, 1, 5, 15, "CH1N"}, {kA, 7, 2, 1, "CH1N"},  {kB, 0, 2, 1, "CH2N"},  {kB, 1, 2, 1, "CH3N"},
    {kB, 6, 2, 16, "CH1N"}, {kB, 7, 2, 17, "CH1N"}, {kB, 13, 2, 1, "CH1N"}, {kB, 14, 2, 1, "CH2N"},
    {kB, 15, 2, 1, "CH3N"}, {kB, 15, 3, 15, "CH1N"},
};

// ITR0..ITR3 of each slave-capable timer: RM0091 17.4.3 (TIM1_SMCR, "TIMx internal trigger
// connection"), 18.4.3 (TIM2/TIM3) and 20.4.3 (TIM15).
struct ItrRow {
    unsigned slave, itr[4];
};
constexpr ItrRow kItrTable[] = {
    {1, {15, 2, 3, 17}},
    {2, {1, 15, 3, 14}},
    {3, {1, 2, 15, 14}},
    {15, {2, 3, 16, 17}},
};
}  // namespace

const std::vector<Stm32f072::TimerPin> &Stm32f072::timer_pins() {
    static const std::vector<TimerPin> pins(std::begin(kTimerPins), std::end(kTimerPins));
    return pins;
}

// Each pin of `port` in a timer's alternate function drives that timer's input.
void Stm32f072::route_timer_inputs(unsigned port, Time now) {
    const uint32_t levels = gpio[port]->input_levels();
    for (const TimerPin &p : kTimerPins) {
        if (p.port != port || !gpio[port]->routed(p.pin, p.af)) continue;
        Stm32f0Tim &t = *timer(p.tim);
        const bool level = ((levels >> p.pin) & 1u) || comp_selects(p.tim, p.signal);
        if (p.signal[0] == 'C' && p.signal[3] == 'N') continue;  // CHxN: an output only
        if (p.signal[0] == 'C') t.channel_input(static_cast<unsigned>(p.signal[2] - '1'), level, now);
        else if (p.signal[0] == 'E') t.etr_input(level, now);
        else t.break_input(level, now);
    }
}

// COMPxOUTSEL (RM0091 15.5.1): whether an enabled comparator's output, high now, goes to this
// timer input (TIM1 BKIN, TIM1 IC1, TIM2 IC4, TIM3 IC1; the OCREF_CLR inputs are not modelled).
bool Stm32f072::comp_selects(unsigned tim, const char *signal) const {
    for (unsigned c = 0; c < 2; ++c) {
        if (!comp.enabled(c) || !comp.output(c)) continue;
        const comp::Outsel o = comp.outsel(c);
        const auto is = [signal](const char *s) { return std::strcmp(signal, s) == 0; };
        if ((o == comp::kTim1Bkin && tim == 1 && is("BKIN")) || (o == comp::kTim1Ic1 && tim == 1 && is("CH1")) ||
            (o == comp::kTim2Ic4 && tim == 2 && is("CH4")) || (o == comp::kTim3Ic1 && tim == 3 && is("CH1")))
            return true;
    }
    return false;
}

// Each OUTSEL timer input: the comparators' outputs ORed with the pins routed to it.
void Stm32f072::route_comp_outputs(Time now) {
    const struct { unsigned tim; const char *signal; } inputs[] = {{1, "BKIN"}, {1, "CH1"}, {2, "CH4"}, {3, "CH1"}};
    for (const auto &in : inputs) {
        bool level = comp_selects(in.tim, in.signal);
        for (const TimerPin &p : kTimerPins)
            if (p.tim == in.tim && std::strcmp(p.signal, in.signal) == 0 && gpio[p.port]->routed(p.pin, p.af))
                level = level || ((gpio[p.port]->input_levels() >> p.pin) & 1u);
        Stm32f0Tim &t = *timer(in.tim);
        if (in.signal[0] == 'B') t.break_input(level, now);
        else t.channel_input(static_cast<unsigned>(in.signal[2] - '1'), level, now);
    }
}

// COMP1_OUT and COMP2_OUT on their AF7 pins (DS9826 table 14).
int Stm32f072::comp_out_pin(unsigned port, unsigned pin) const {
    if (port != 0 || !gpio[0]->routed(pin, 7)) return -1;
    if (pin == 0 || pin == 6 || pin == 11) return comp.output(0);
    if (pin == 2 || pin == 7 || pin == 12) return comp.output(1);
    return -1;
}

// MCO (RM0091 6.2.13, 6.4.2 CFGR MCO, MCOPRE, PLLNODIV): the clock it puts out, 0 if none.
uint64_t Stm32f072::mco_hz(Time now) { return rcc.mco_clock(now).hz; }

// MCO's clock changes only with RCC (a register write, a SYSCLK switch, an oscillator becoming
// ready or stopping): PA8 shows it as a clock state, not as edges, and TIM14's TI1 follows.
void Stm32f072::update_mco(Time now) {
    if (mco_event_ == kNoMcoEvent) return;  // during construction
    const Stm32f0Rcc::McoClock c = rcc.mco_clock(now);
    if (c.changes_at == kNever) sched_->cancel(mco_event_);
    else sched_->at(mco_event_, c.changes_at);
    const bool changed = c.hz != mco_hz_;
    mco_hz_ = c.hz;
    const uint64_t pa8 = gpio[0]->routed(kMcoPin, kMcoAf) ? c.hz : 0;
    if (pa8 != pa8_hz_) {
        pa8_hz_ = pa8;
        sink_.event(now, "pin", "PA8 clock " + std::to_string(pa8) + " Hz");
    }
    if (changed) tim14.remap_source_changed(now);
}

Stm32f072::PinClock Stm32f072::pin_clock(unsigned port, unsigned pin) const {
    // 6.2.13 says nothing of the duty; a divided clock is a 50 % square wave, and so is this one.
    if (port == 0 && pin == kMcoPin && gpio[0]->routed(kMcoPin, kMcoAf)) return {mco_hz_, mco_hz_ ? 0.5 : 0.0};
    return {0, 0.0};
}

// TIM14_OR TI1_RMP (RM0091 19.4.11): RTCCLK (the RTC is not modelled), HSE/32, MCO.
uint64_t Stm32f072::tim14_ti1_hz(tim::Ti1Remap source, Time now) {
    switch (source) {
    case tim::kTi1HseDiv32: return rcc::HSERDY.on(rcc.peek(rcc::CR, now)) ? hse_hz_ / 32 : 0;
    case tim::kTi1Mco: return mco_hz(now);
    default: return 0;
    }
}

const std::vector<Stm32f072::IrqBlock> &Stm32f072::irq_blocks() {
    static const std::vector<IrqBlock> blocks = [] {
        static std::vector<std::string> names;  // the lower-case names, kept for the table's lifetime
        std::vector<std::pair<std::string, IrqBlock>> rows;
        for (const BlockInfo &b : kBlocks) {
            if (b.irq == kNoLine || b.irq == kIrqRccCrs || b.irq == kIrqFlash || b.irq == kIrqWwdg) continue;
            std::string n = b.name;
            for (char &ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
            rows.push_back({n, {nullptr, b.base, b.irq}});
        }
        for (const auto &[n, line] : {std::pair{"dma1_ch1", kDmaLines[0]}, std::pair{"dma1_ch2_3", kDmaLines[1]},
                                      std::pair{"dma1_ch4_7", kDmaLines[2]}})
            rows.push_back({n, {nullptr, base("DMA1"), line}});
        names.reserve(rows.size());
        std::vector<IrqBlock> out;
        for (auto &[n, b] : rows) {
            names.push_back(n);
            b.name = names.back().c_str();
            out.push_back(b);
        }
        return out;
    }();
    return blocks;
}

const Stm32f072::IrqBlock *Stm32f072::irq_block(const std::string &name) {
    for (const auto &b : irq_blocks())
        if (name == b.name) return &b;
    return nullptr;
}

Stm32f0Tim *Stm32f072::timer(unsigned n) {
    switch (n) {
    case 1: return &tim1;
    case 2: return &tim2;
    case 3: return &tim3;
    case 14: return &tim14;
    case 15: return &tim15;
    case 16: return &tim16;
    case 17: return &tim17;
    case 6: return &tim6;
    case 7: return &tim7;
    default: return nullptr;
    }
}

Stm32f0Usart *Stm32f072::usart(unsigned n) { return n == 1 ? &usart1 : n == 2 ? &usart2 : nullptr; }

EventSink &Stm32f072::sink_at(uint32_t base) {
    sinks_.push_back(std::make_unique<BlockSink>(sink_, base));
    return *sinks_.back();
}

Stm32f072::Stm32f072(EventSink &sink, Scheduler &sched, I2cBus &i2c1_bus, Host host, RccTiming rcc_timing,
                     FlashTiming flash_timing, LowPowerTiming low_power_timing)
    : sink_(sink),
      host_(std::move(host)),
      rcc(sink_at(base("RCC")), sched,
          [this](Time now) {
              for (auto *t : timers_) t->clock_changed(now);
              wwdg.clock_changed(now);
              host_.set_cpu_clock_hz(rcc.hclk_hz());
              update_mco(now);
          },
          rcc_timing),
      flash(sink_at(base("FLASH")), sched, [this](bool l) { host_.set_irq(irq("FLASH"), l); },
            FlashArray{[this](uint32_t off, void *buf, unsigned n) { return host_.mem_read(flash::kBase + off, buf, n); },
                       [this](uint32_t off, const void *buf, unsigned n) { return host_.flash_store(off, buf, n); }},
            flash_timing),
      i2c1("I2C1", sink_at(base("I2C1")), sched, i2c1_bus, [this](bool l) { host_.set_irq(irq("I2C1"), l); },
           [this] { return rcc.i2c1_clk_hz(); }),
      i2c2("I2C2", sink_at(base("I2C2")), sched, i2c2_bus, [this](bool l) { host_.set_irq(irq("I2C2"), l); },
           [this] { return rcc.pclk_hz(); }),  // I2C2 is clocked by PCLK (RM0091 6.2)
      tim1("TIM1", sink_at(base("TIM1")), sched, [this](bool l) { host_.set_irq(irq("TIM1"), l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim1Shape),
      tim2("TIM2", sink_at(base("TIM2")), sched, [this](bool l) { host_.set_irq(irq("TIM2"), l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim2Shape),
      tim3("TIM3", sink_at(base("TIM3")), sched, [this](bool l) { host_.set_irq(irq("TIM3"), l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim3Shape),
      tim14("TIM14", sink_at(base("TIM14")), sched, [this](bool l) { host_.set_irq(irq("TIM14"), l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim14Shape),
      tim15("TIM15", sink_at(base("TIM15")), sched, [this](bool l) { host_.set_irq(irq("TIM15"), l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim15Shape),
      tim16("TIM16", sink_at(base("TIM16")), sched, [this](bool l) { host_.set_irq(irq("TIM16"), l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim16Shape),
      tim17("TIM17", sink_at(base("TIM17")), sched, [this](bool l) { host_.set_irq(irq("TIM17"), l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim17Shape),
      tim6("TIM6", sink_at(base("TIM6")), sched,
           [this](bool l) {
               tim6_level_ = l;
               host_.set_irq(kIrqTim6Dac, tim6_level_ || dac_level_);
           },
           [this] { return rcc.timclk_hz(); }, tim::kTim6Shape),
      tim7("TIM7", sink_at(base("TIM7")), sched, [this](bool l) { host_.set_irq(kIrqTim7, l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim6Shape),
      usart1("USART1", sink_at(base("USART1")), sched, [this](bool l) { host_.set_irq(irq("USART1"), l); },
             [this] { return rcc.usart1_clk_hz(); }),
      usart2("USART2", sink_at(base("USART2")), sched, [this](bool l) { host_.set_irq(irq("USART2"), l); },
             [this] { return rcc.usart2_clk_hz(); }),
      iwdg(sink_at(base("IWDG")), sched,
           [this](Time t, const char *why) { host_.request_reset(t, Stm32f0Rcc::ResetCause::Iwdg, why); }),
      wwdg(sink_at(base("WWDG")), sched, [this](bool l) { host_.set_irq(irq("WWDG"), l); }, [this] { return rcc.pclk_hz(); },
           [this](Time t, const char *why) { host_.request_reset(t, Stm32f0Rcc::ResetCause::Wwdg, why); }),
      dma(sink_at(base("DMA1")),
          DmaBus{[this](uint32_t a, unsigned n, Time t, uint32_t &v) { return dma_read(a, n, t, v); },
                 [this](uint32_t a, unsigned n, uint32_t v, Time t) { return dma_write(a, n, v, t); }},
          [this](unsigned ch, bool level) {
              // RM0091 table 37: channel 1 alone, 2-3 and 4-7 share a line.
              dma_level_[ch] = level;
              const unsigned line = kDmaLines[ch == 0 ? 0 : ch <= 2 ? 1 : 2];
              const unsigned lo = ch == 0 ? 0 : ch <= 2 ? 1 : 3, hi = ch == 0 ? 0 : ch <= 2 ? 2 : 6;
              bool any = false;
              for (unsigned c = lo; c <= hi; ++c) any = any || dma_level_[c];
              host_.set_irq(line, any);
          }),
      crc(sink_at(base("CRC"))),
      adc(sink_at(base("ADC")), sched,
          [this](bool l) {
              adc_level_ = l;
              host_.set_irq(kIrqAdcComp, adc_level_ || exti_adc_comp_level_);
          },
          [this](uint32_t ckmode) { return rcc.adc_clk_hz(ckmode); },
          AdcInputs{.pin_v = [this](unsigned ch, Time t) { return adc_pin_v(ch, t); }}),
      dac(sink_at(base("DAC")),
          [this](bool l) {
              dac_level_ = l;
              host_.set_irq(kIrqTim6Dac, tim6_level_ || dac_level_);
          },
          [this] { return adc.vdda_v(); }),
      spi1("SPI1", sink_at(base("SPI1")), sched, [this](bool l) { host_.set_irq(irq("SPI1"), l); }, [this] { return rcc.pclk_hz(); }),
      spi2("SPI2", sink_at(base("SPI2")), sched, [this](bool l) { host_.set_irq(irq("SPI2"), l); }, [this] { return rcc.pclk_hz(); }),
      syscfg(sink_at(base("SYSCFG"))),
      exti(sink_at(base("EXTI")), [this](unsigned line, bool level) {
          if (line == kIrqAdcComp) exti_adc_comp_level_ = level;  // COMP1/COMP2 (lines 21, 22) share it with the ADC
          host_.set_irq(line, line == kIrqAdcComp ? adc_level_ || level : level);
      }),
      pwr(sink_at(base("PWR")), [this](bool level, Time t) { exti.input(16, level, t); }),  // RM0091 11.2.5: line 16 is the PVD
      rtc(sink_at(base("RTC")), sched,
          [this] {
              const auto c = rcc.rtc_clock();
              return Stm32f0Rtc::Clock{c.hz, c.since};
          },
          [this] { return pwr.backup_writable(); }, [this](unsigned line, bool level, Time t) { rtc_output(line, level, t); }),
      comp(sink_at(base("SYSCFG")), sched,
           CompInputs{[this](unsigned pin, Time t) { return pin_voltage(0, pin, t); }, [this] { return adc.vrefint_v(); }}),
      lp_timing_(low_power_timing) {
    sched_ = &sched;
    // The comparators (RM0091 15): COMP_CSR in SYSCFG's page; each output on its EXTI line
    // (21, 22: NVIC line 12 with the ADC), its COMPx_OUT pins and the OUTSEL timer input. They
    // compare again when the DAC's output moves (SW1 and INSEL 4/5 reach it) or port A does.
    syscfg.comp = &comp;
    comp.on_output = [this](unsigned c, bool level, Time t) {
        exti.input(comp::kExtiLine[c], level, t);
        if (sink_.recording()) {
            std::string pins;
            for (unsigned pin : {0u, 2u, 6u, 7u, 11u, 12u})
                if (comp_out_pin(0, pin) >= 0 && (pin == 0 || pin == 6 || pin == 11) == (c == 0)) pins += " PA" + std::to_string(pin);
            sink_.event(t, "comp", "COMP" + std::to_string(c + 1) + " OUT " + (level ? "1" : "0") + (pins.empty() ? "" : " on" + pins));
        }
        route_comp_outputs(t);
    };
    dac.on_output = [this](Time t, unsigned, double) { comp.inputs_changed(t); };
    mco_event_ = sched.add([this](Time t) { update_mco(t); });
    // Every NVIC line goes through set_line, which holds them back while the chip is in Stop
    // or Standby (the blocks' lambdas call host_.set_irq when they drive a line).
    forward_irq_ = std::move(host_.set_irq);
    host_.set_irq = [this](unsigned line, bool level) { set_line(line, level); };
    lp_sched_ = &sched;
    wake_event_ = sched.add([this](Time t) { wake(t); });
    exti.on_interrupt_request = [this](uint32_t lines, Time t) { exti_requested(lines, t); };
    pwr.on_wkup_edge = [this](unsigned x, Time t) {  // table 19: a WKUP pin leaves Standby (not Stop)
        if (low_power_ == LowPower::standby) wake_source(t, ("WKUP" + std::to_string(x) + " rising edge").c_str());
    };
    // The backup domain (RM0091 5.1.4, 6.1.3): RCC_BDCR and the RTC take writes with DBP set;
    // BDRST resets the RTC; a change of RTCCLK lets the RTC count up to it on the old clock.
    rcc.backup_writable = [this] { return pwr.backup_writable(); };
    rcc.rtc_clock_changing = [this](Time t) { rtc.clock_changing(t); };
    rcc.on_backup_reset = [this](Time t) { rtc.reset(t); };
    tim1.split_cc_irq([this](bool l) { host_.set_irq(kIrqTim1Cc, l); });
    hse_hz_ = rcc_timing.hse_hz;
    for (const ItrRow &r : kItrTable)
        for (unsigned n = 0; n < 4; ++n) timer(r.slave)->connect_itr(n, *timer(r.itr[n]));
    tim14.remap_source_hz = [this](tim::Ti1Remap source, Time now) { return tim14_ti1_hz(source, now); };
    wire_conversion_triggers();
    rcc.irq = [this](bool l) { host_.set_irq(irq("RCC"), l); };
    rcc.nmi = [this](bool l) { host_.set_irq(kNmi, l); };  // RM0091 6.2.7: CSSI is linked to the NMI
    iwdg.on_start = [this](Time t) { rcc.force_lsi_on(t); };  // RM0091 6.2: a started IWDG forces the LSI on
    // DMA requests of the STM32F07x (RM0091 table 30) with SYSCFG_CFGR1's remap bits (9.1.1).
    // The controller polls a channel's requests only to serve one at once
    // (Stm32f0Dma::service), so a timer's request is acknowledged when it is seen.
    using namespace syscfg;
    const auto when = [this](Field remap, bool set) { return [this, remap, set] { return syscfg.remapped(remap) == set; }; };
    const auto always = [] { return true; };
    const auto route = [this](unsigned channel, std::function<bool()> cond, std::function<bool()> req) {
        dma_routes_[channel - 1].push_back({std::move(cond), std::move(req)});
    };
    const auto timer = [](Stm32f0Tim &t, unsigned line) {
        return [&t, line] {
            if (!t.dma_request(line)) return false;
            t.dma_acknowledge(line);
            return true;
        };
    };
    const auto tim16_17 = [this](Field rmp, Field rmp2, int which) {  // 0: neither, 1: RMP only, 2: RMP2
        return [this, rmp, rmp2, which] {
            const bool r2 = syscfg.remapped(rmp2), r1 = syscfg.remapped(rmp);
            return which == 2 ? r2 : !r2 && (which == 1) == r1;
        };
    };
    route(1, when(ADC_DMA_RMP, false), [this] { return adc.dma_request(); });
    route(2, when(ADC_DMA_RMP, true), [this] { return adc.dma_request(); });
    route(3, always, timer(tim6, tim::kDmaUpdate));  // table 30: TIM6_UP with DAC_Channel1, TIM7_UP with DAC_Channel2
    route(4, always, timer(tim7, tim::kDmaUpdate));
    for (unsigned ch : {0u, 1u})  // RM0091 table 30: DAC_Channel1 on channel 3, DAC_Channel2 on 4
        route(3 + ch, always, [this, ch] {
            if (!dac.dma_request(ch)) return false;
            dac.dma_acknowledge(ch);
            return true;
        });
    dma.on_end_of_transfer = [this](unsigned ch) {
        if (ch == (syscfg.remapped(ADC_DMA_RMP) ? 1u : 0u)) adc.dma_end_of_transfer();
    };
    route(2, when(USART1_TX_DMA_RMP, false), [this] { return usart1.dma_tx_request(); });
    route(4, when(USART1_TX_DMA_RMP, true), [this] { return usart1.dma_tx_request(); });
    route(3, when(USART1_RX_DMA_RMP, false), [this] { return usart1.dma_rx_request(); });
    route(5, when(USART1_RX_DMA_RMP, true), [this] { return usart1.dma_rx_request(); });
    route(4, when(USART2_DMA_RMP, false), [this] { return usart2.dma_tx_request(); });
    route(7, when(USART2_DMA_RMP, true), [this] { return usart2.dma_tx_request(); });
    route(5, when(USART2_DMA_RMP, false), [this] { return usart2.dma_rx_request(); });
    route(6, when(USART2_DMA_RMP, true), [this] { return usart2.dma_rx_request(); });
    route(2, when(I2C1_DMA_RMP, false), [this] { return i2c1.dma_tx_request(); });
    route(6, when(I2C1_DMA_RMP, true), [this] { return i2c1.dma_tx_request(); });
    route(3, when(I2C1_DMA_RMP, false), [this] { return i2c1.dma_rx_request(); });
    route(7, when(I2C1_DMA_RMP, true), [this] { return i2c1.dma_rx_request(); });
    route(4, always, [this] { return i2c2.dma_tx_request(); });
    route(5, always, [this] { return i2c2.dma_rx_request(); });
    route(2, always, [this] { return spi1.dma_rx_request(); });
    route(3, always, [this] { return spi1.dma_tx_request(); });
    route(4, when(SPI2_DMA_RMP, false), [this] { return spi2.dma_rx_request(); });
    route(5, when(SPI2_DMA_RMP, false), [this] { return spi2.dma_tx_request(); });
    route(6, when(SPI2_DMA_RMP, true), [this] { return spi2.dma_rx_request(); });
    route(7, when(SPI2_DMA_RMP, true), [this] { return spi2.dma_tx_request(); });
    route(2, when(TIM1_DMA_RMP, false), timer(tim1, tim::kDmaCc1));
    route(3, when(TIM1_DMA_RMP, false), timer(tim1, tim::kDmaCc2));
    route(5, when(TIM1_DMA_RMP, false), timer(tim1, tim::kDmaCc3));
    for (unsigned cc : {tim::kDmaCc1, tim::kDmaCc2, tim::kDmaCc3}) route(6, when(TIM1_DMA_RMP, true), timer(tim1, cc));
    route(4, always, timer(tim1, tim::kDmaCc4));
    route(5, always, timer(tim1, tim::kDmaUpdate));
    route(1, always, timer(tim2, tim::kDmaCc3));
    route(2, always, timer(tim2, tim::kDmaUpdate));
    route(5, always, timer(tim2, tim::kDmaCc1));
    route(3, when(TIM2_DMA_RMP, false), timer(tim2, tim::kDmaCc2));
    route(4, when(TIM2_DMA_RMP, false), timer(tim2, tim::kDmaCc4));
    for (unsigned cc : {tim::kDmaCc2, tim::kDmaCc4}) route(7, when(TIM2_DMA_RMP, true), timer(tim2, cc));
    route(2, always, timer(tim3, tim::kDmaCc3));
    route(3, always, timer(tim3, tim::kDmaCc4));
    route(3, always, timer(tim3, tim::kDmaUpdate));
    route(4, when(TIM3_DMA_RMP, false), timer(tim3, tim::kDmaCc1));
    route(6, when(TIM3_DMA_RMP, true), timer(tim3, tim::kDmaCc1));
    for (unsigned line : {tim::kDmaCc1, tim::kDmaUpdate}) route(5, always, timer(tim15, line));
    for (unsigned line : {tim::kDmaCc1, tim::kDmaUpdate}) {
        route(3, tim16_17(TIM16_DMA_RMP, TIM16_DMA_RMP2, 0), timer(tim16, line));
        route(4, tim16_17(TIM16_DMA_RMP, TIM16_DMA_RMP2, 1), timer(tim16, line));
        route(6, tim16_17(TIM16_DMA_RMP, TIM16_DMA_RMP2, 2), timer(tim16, line));
        route(1, tim16_17(TIM17_DMA_RMP, TIM17_DMA_RMP2, 0), timer(tim17, line));
        route(2, tim16_17(TIM17_DMA_RMP, TIM17_DMA_RMP2, 1), timer(tim17, line));
        route(7, tim16_17(TIM17_DMA_RMP, TIM17_DMA_RMP2, 2), timer(tim17, line));
    }
    for (unsigned c = 0; c < dma::kChannels; ++c)
        dma.request[c] = [this, c] {
            if (syscfg.cfgr1() != dma_routes_cfgr1_) {
                dma_routes_cfgr1_ = syscfg.cfgr1();
                for (unsigned k = 0; k < dma::kChannels; ++k) {
                    dma_active_[k].clear();
                    for (const auto &r : dma_routes_[k])
                        if (r.when()) dma_active_[k].push_back(&r.request);
                }
            }
            for (const auto *request : dma_active_[c])
                if ((*request)()) return true;
            return false;
        };
    for (int p = 0; p < 6; ++p) {
        const char name[] = {'G', 'P', 'I', 'O', static_cast<char>('A' + p), 0};
        gpio[p] = std::make_unique<Stm32f0Gpio>(sink_at(info(name).base), static_cast<char>('A' + p));
        gpio[p]->on_input_change = [this, p](Time t, uint32_t) {
            update_wkup_pins(t);
            route_exti(t);
            update_chip_selects(t);
            route_timer_inputs(static_cast<unsigned>(p), t);
            if (p == 0) comp.inputs_changed(t);
        };
    }
    syscfg.on_exti_mux = [this](Time t) { route_exti(t); };
    for (unsigned n : {1u, 2u}) {
        Stm32f0Spi &spi = n == 1 ? spi1 : spi2;
        spi.nss_input_low = [this, n] { return spi_nss_low(n); };
    }
    // The bus map, from the block table: each block's model by its name.
    const std::pair<const char *, BusBlock *> models[] = {
        {"DMA1", &dma},    {"CRC", &crc},       {"GPIOA", gpio[0].get()}, {"GPIOB", gpio[1].get()}, {"GPIOC", gpio[2].get()},
        {"GPIOD", gpio[3].get()}, {"GPIOE", gpio[4].get()}, {"GPIOF", gpio[5].get()}, {"SYSCFG", &syscfg}, {"EXTI", &exti},
        {"RCC", &rcc},     {"FLASH", &flash},   {"TIM1", &tim1},  {"TIM2", &tim2},   {"TIM3", &tim3},   {"TIM14", &tim14},
        {"TIM15", &tim15}, {"TIM16", &tim16},   {"TIM17", &tim17}, {"I2C1", &i2c1},  {"I2C2", &i2c2},   {"USART2", &usart2},
        {"SPI1", &spi1},   {"SPI2", &spi2},     {"USART1", &usart1}, {"IWDG", &iwdg}, {"WWDG", &wwdg},
        {"ADC", &adc},     {"DAC", &dac},   {"TIM6", &tim6},  {"TIM7", &tim7},       {"PWR", &pwr},    {"RTC", &rtc},
    };
    for (const auto &[name, model] : models) {
        const BlockInfo &b = [&]() -> const BlockInfo & {
            for (const BlockInfo &x : kBlocks)
                if (std::strcmp(x.name, name) == 0) return x;
            throw std::logic_error(std::string("bus map: no block ") + name);
        }();
        std::function<bool()> clocked;  // IWDG, EXTI, RCC, FLASH: no enable bit of their own
        const unsigned bit = b.enable_bit;
        if (b.bus == Bus::ahb) clocked = [this, bit] { return rcc.enabled_ahb(bit); };
        else if (b.bus == Bus::apb1) clocked = [this, bit] { return rcc.enabled_apb1(bit); };
        else if (b.bus == Bus::apb2) clocked = [this, bit] { return rcc.enabled_apb2(bit); };
        map_.push_back({b.base, 0x400, model, model->name(), clocked});
        if (b.resets) resets_.push_back({b.bus == Bus::ahb ? rcc::AHBRSTR : b.bus == Bus::apb1 ? rcc::APB1RSTR : rcc::APB2RSTR, bit, model});
        if (std::strncmp(name, "TIM", 3) == 0) timers_.push_back(static_cast<Stm32f0Tim *>(model));
    }
    for (const auto &k : kUnmodelled) {
        const bool left_out = std::any_of(std::begin(kLeftOut), std::end(kLeftOut),
                                          [&](const char *n) { return std::strcmp(n, k.name) == 0; });
        map_.push_back({k.base, 0x400, nullptr, k.name, nullptr, std::string(k.name) + " not modelled",
                        left_out ? GapScope::block : GapScope::access});
    }
    apb_pages_.fill(-1);
    ahb2_pages_.fill(-1);
    for (size_t i = 0; i < map_.size(); ++i) {
        const Mapping &m = map_[i];
        const bool apb = m.base >= kApbBase && m.base - kApbBase < kApbPages * 0x400u;
        int16_t &slot = apb ? apb_pages_[(m.base - kApbBase) >> 10] : ahb2_pages_.at((m.base - kAhb2Base) >> 10);
        if (m.size != 0x400 || (m.base & 0x3FFu) || slot != -1) throw std::logic_error(std::string("bus map: ") + m.name);
        slot = static_cast<int16_t>(i);
    }
    rcc.on_peripheral_reset = [this](uint32_t reg, unsigned bit, Time now) {
        for (const auto &r : resets_)
            if (r.reg == reg && r.bit == bit) r.block->reset(now);
        if (reg == rcc::APB2RSTR && bit == info("SYSCFG").enable_bit) {
            route_exti(now);  // the multiplexers back to port A
            comp.block_reset(now);
            route_comp_outputs(now);
        }
    };
}

// The timers' outputs that start conversions: the ADC's TRG0-TRG4 (RM0091 13.6.1, external triggers:
// TIM1_TRGO, TIM1_CC4, TIM2_TRGO, TIM3_TRGO, TIM15_TRGO) and the DAC's TSEL (14.5.3: 000
// TIM6_TRGO, 001 TIM3_TRGO, 010 TIM7_TRGO, 011 TIM15_TRGO, 100 TIM2_TRGO). A timer wakes
// up for its TRGO only while a converter listens, and is told when that changes.
void Stm32f072::wire_conversion_triggers() {
    constexpr int kNone = -1;
    const struct { Stm32f0Tim *tim; int adc_trg, dac_trg; } routes[] = {
        {&tim1, 0, kNone}, {&tim2, 2, 4}, {&tim3, 3, 1}, {&tim15, 4, 3}, {&tim6, kNone, 0}, {&tim7, kNone, 2}};
    for (const auto &r : routes) {
        const int a = r.adc_trg, d = r.dac_trg;
        r.tim->on_trgo = [this, a, d](Time t) {
            if (a != kNone) adc.external_trigger(static_cast<unsigned>(a), t);
            if (d != kNone) dac.external_trigger(static_cast<unsigned>(d), t);
        };
        r.tim->trgo_listened = [this, a, d] {
            return (a != kNone && adc.listens_to(static_cast<unsigned>(a))) || (d != kNone && dac.listens_to(static_cast<unsigned>(d)));
        };
    }
    constexpr unsigned kCc4 = 3, kTrgTim1Cc4 = 1;
    tim1.on_cc_event = [this](Time t, unsigned ch) {
        if (ch == kCc4) adc.external_trigger(kTrgTim1Cc4, t);
    };
    tim1.cc_event_listened = [this](unsigned ch) { return ch == kCc4 && adc.listens_to(kTrgTim1Cc4); };
    const auto changed = [this](Time t) {
        for (Stm32f0Tim *tm : {&tim1, &tim2, &tim3, &tim15, &tim6, &tim7}) tm->listeners_changed(t);
    };
    adc.on_listening_changed = changed;
    dac.on_listening_changed = changed;
}

// Each EXTI line x follows pin x of the port SYSCFG_EXTICR selects. The multiplexer sits
// before the edge detector, so switching it between pins at different levels is an edge.
void Stm32f072::route_exti(Time now) {
    for (unsigned line = 0; line < exti::kGpioLines; ++line) {
        const unsigned port = syscfg.exti_port(line);
        exti.input(line, (gpio[port]->input_levels() >> line) & 1u, now);
    }
}

void Stm32f072::attach_spi(const SpiWiring &wiring, SpiTarget &target) {
    Stm32f0Spi &spi = wiring.spi == 1 ? spi1 : spi2;
    spi_devices_.push_back({wiring, &spi, &target, false});
    spi.exchange = [this, &spi](Time t, uint32_t mosi, unsigned bits, unsigned mode) {
        return spi_exchange(spi, t, mosi, bits, mode);
    };
}

// A chip select follows its pin while the firmware drives it as an output; a pin in any other
// mode selects nothing.
void Stm32f072::update_chip_selects(Time now) {
    for (auto &d : spi_devices_) {
        const Stm32f0Gpio &port = *gpio[d.wiring.cs_port];
        const bool selected = port.mode(d.wiring.cs_pin) == gpio::kOutput && !((port.input_levels() >> d.wiring.cs_pin) & 1u);
        if (selected == d.selected) continue;
        d.selected = selected;
        if (selected) d.target->select(now);
        else d.target->deselect(now);
    }
}

// One frame on the bus of `spi`: every selected device whose SCK and MOSI pins are routed sees
// it; MISO reads what the devices drive (1 where none does), or 0 from a MISO pin not routed.
uint32_t Stm32f072::spi_exchange(Stm32f0Spi &spi, Time t, uint32_t mosi, unsigned bits, unsigned mode) {
    update_chip_selects(t);
    uint32_t miso = ~0u;
    bool miso_routed = false;
    for (auto &d : spi_devices_) {
        if (d.spi != &spi) continue;
        const bool miso_pin = spi_pin_routed(d.wiring.miso);
        miso_routed = miso_routed || miso_pin;
        if (!d.selected || !spi_pin_routed(d.wiring.sck) || !spi_pin_routed(d.wiring.mosi)) continue;
        const uint32_t out = d.target->exchange(t, mosi, bits, mode);
        if (miso_pin) miso &= out;
    }
    return miso_routed ? miso : 0u;
}

// The NSS pins of datasheet table 14 (alternate function 0): SPI1_NSS on PA4 or PA15,
// SPI2_NSS on PB12. A pin not routed to NSS leaves the input high.
bool Stm32f072::spi_nss_low(unsigned spi) const {
    const SpiPin pins[] = {{0, 4, 0}, {0, 15, 0}, {1, 12, 0}};
    for (const SpiPin &p : pins) {
        if ((spi == 1) != (p.port == 0) || !spi_pin_routed(p)) continue;
        if (!((gpio[p.port]->input_levels() >> p.pin) & 1u)) return true;
    }
    return false;
}

const Stm32f072::Mapping *Stm32f072::find(uint32_t addr) const {
    int16_t i = -1;
    if (addr >= kApbBase && addr - kApbBase < kApbPages * 0x400u) i = apb_pages_[(addr - kApbBase) >> 10];
    else if (addr >= kAhb2Base && addr - kAhb2Base < kAhb2Pages * 0x400u) i = ahb2_pages_[(addr - kAhb2Base) >> 10];
    return i < 0 ? nullptr : &map_[static_cast<size_t>(i)];
}

void Stm32f072::system_reset(Time now, Stm32f0Rcc::ResetCause cause) {
    const bool from_standby = low_power_ == LowPower::standby;
    if (low_power_ != LowPower::run) sink_.event(now, "low_power", from_standby ? "Standby ends in a reset" : "Stop ends in a reset");
    low_power_ = LowPower::run;
    wake_at_ = kNever;
    lp_sched_->cancel(wake_event_);
    flash.reset(now);
    for (auto &g : gpio) g->reset(now);
    i2c1.reset(now);
    i2c2.reset(now);
    for (auto *t : timers_) t->reset(now);
    usart1.reset(now);
    usart2.reset(now);
    spi1.reset(now);
    spi2.reset(now);
    iwdg.reset(now);
    wwdg.reset(now);
    dma.reset(now);
    crc.reset(now);
    adc.reset(now);
    dac.reset(now);
    syscfg.reset(now);
    exti.reset(now);
    route_exti(now);
    // The RTC and its backup registers are in the backup domain: a reset keeps them. A reset
    // out of Standby (its wake-up, the IWDG or NRST) sets SBF (RM0091 5.4.2).
    if (cause == Stm32f0Rcc::ResetCause::PowerOn) pwr.power_on_reset(now);
    else if (from_standby) pwr.standby_reset(now);
    else pwr.reset(now);
    rcc.system_reset(now, cause);
    rtc.system_reset(now);
    comp.reset(now);
    route_comp_outputs(now);
    update_mco(now);
    release_lines();
    update_wkup_pins(now);
}

// ---- low-power modes (RM0091 5.3) ----

void Stm32f072::set_line(unsigned line, bool level) {
    if (line >= line_level_.size()) return;
    line_level_[line] = level;
    if (low_power_ != LowPower::run) return;  // held until the wake-up (or a reset)
    line_forwarded_[line] = level;
    forward_irq_(line, level);
}

void Stm32f072::release_lines() {
    for (unsigned line = 0; line < line_level_.size(); ++line) {
        if (line_level_[line] == line_forwarded_[line]) continue;
        line_forwarded_[line] = line_level_[line];
        forward_irq_(line, line_level_[line]);
    }
}

void Stm32f072::core_sleep(Time now, bool deep, bool wfe) {
    if (!deep || low_power_ != LowPower::run) return;  // 5.3.3: Sleep mode stops the core's clock only
    if (wfe) {
        if (!wfe_reported_)
            sink_.unmodelled(now, 0xE000ED10u, "WFE with SCB_SCR.SLEEPDEEP: Stop/Standby entry on WFE not modelled "
                                               "(QEMU 7.2's WFE does not halt the core, it runs on with every clock)");
        wfe_reported_ = true;
        return;
    }
    const pwr::DeepSleep mode = pwr.deep_sleep(now);
    if (mode == pwr::DeepSleep::standby_refused) return;
    sleep_at_ = now;
    if (mode == pwr::DeepSleep::standby) {
        // 5.3.6: the 1.8 V domain is powered off (SRAM and registers lost, which the reset at
        // the wake-up models), the LSI/LSE, RTC and IWDG run on.
        low_power_ = LowPower::standby;
        wake_delay_ = lp_timing_.standby;
        sink_.event(now, "low_power", "Standby entered");
    } else {
        // 5.3.5: the 1.8 V domain's clocks stop; SRAM and registers are kept.
        low_power_ = LowPower::stop;
        const bool lp_regulator = mode == pwr::DeepSleep::stop_low_power_regulator;
        wake_delay_ = lp_regulator ? lp_timing_.stop_regulator_low_power : lp_timing_.stop_regulator_run;
        sink_.event(now, "low_power", lp_regulator ? "Stop entered, regulator in low-power mode" : "Stop entered, regulator in run mode");
    }
    rcc.enter_stop(now);
    rtc.clock_changed(now);
    tim14.remap_source_changed(now);
}

// Table 18 (Stop mode exit, entered by WFI): any EXTI line in interrupt mode whose NVIC vector
// is enabled. The lines the models raise: GPIO 0-15, PVD 16, RTC alarm 17, RTC wakeup 20,
// COMP1/COMP2 21-22 and the software triggers; RTC tamper/time-stamp 19, VDDIO2 31 and the
// wake-ups of I2C1 (23), USART1 (25), USART2 (26) and CEC (27) are lines of blocks or features
// not modelled here, so they never fire.
void Stm32f072::exti_requested(uint32_t lines, Time t) {
    if (low_power_ != LowPower::stop) return;
    for (const exti::IrqGroup &g : exti::kIrqGroups) {
        if (!(lines & g.lines)) continue;
        if (host_.irq_enabled && !host_.irq_enabled(g.nvic)) continue;  // pending, but it does not wake the core
        wake_source(t, "EXTI interrupt");
        return;
    }
}

// The RTC's alarm A, tamper/time-stamp and wakeup outputs (EXTI lines 17, 19, 20): a rising
// one is a wake-up event (5.4.2 WUF) and leaves Standby (table 19).
void Stm32f072::rtc_output(unsigned line, bool level, Time t) {
    if (level) {
        pwr.wakeup_event(t);
        if (low_power_ == LowPower::standby) wake_source(t, line == 17 ? "RTC alarm A" : line == 20 ? "RTC wakeup timer" : "RTC tamper/time-stamp");
    }
    exti.input(line, level, t);
}

// The bonded WKUPx pins' input levels to PWR (5.3.6: a rising edge wakes from Standby).
void Stm32f072::update_wkup_pins(Time t) {
    uint32_t levels = 0;
    for (unsigned x = 0; x < 8; ++x) {
        const pwr::WkupPin &w = pwr::kWkupPins[x];
        if (w.bonded && gpio[w.port]->pin_level(w.pin) == 1) levels |= 1u << x;  // the pin itself, whatever its mode
    }
    pwr.wkup_levels(levels, t);
}

void Stm32f072::wake_source(Time t, const char *what) {
    if (low_power_ == LowPower::run || wake_at_ != kNever) return;
    wake_at_ = t + wake_delay_;
    sink_.event(t, "low_power", std::string("wake-up: ") + what);
    lp_sched_->at(wake_event_, wake_at_);
}

void Stm32f072::wake(Time t) {
    wake_at_ = kNever;
    if (low_power_ == LowPower::standby) {
        // 5.3.6: leaving Standby is a power reset: everything but the backup domain and PWR_CSR
        // resets (system_reset, with SBF set); the host loses SRAM.
        host_.request_reset(t, Stm32f0Rcc::ResetCause::Standby, "wake-up from Standby");
        return;
    }
    if (low_power_ != LowPower::stop) return;
    low_power_ = LowPower::run;
    char b[96];
    std::snprintf(b, sizeof b, "Stop exit after %lld ns asleep, SYSCLK on HSI", static_cast<long long>(t - sleep_at_));
    sink_.event(t, "low_power", b);
    rcc.exit_stop(t);
    rtc.clock_changed(t);
    tim14.remap_source_changed(t);
    release_lines();
}

namespace {
// System memory's modelled words (read-only constants): unique ID (RM0091 33.1), option bytes,
// flash size (33.2), the ADC calibration values. False for the rest (the bootloader ROM).
bool system_word(const Stm32f0Flash &flash, const Stm32f0Adc &adc, uint32_t word, uint32_t &w) {
    if (word >= kUidBase && word < kUidBase + 12) w = Stm32f0Identity::kUid[(word - kUidBase) / 4];
    else if (word >= flash::kOptionBytesBase && word < flash::kOptionBytesBase + 4 * flash::kOptionWords)
        w = flash.option_word((word - flash::kOptionBytesBase) / 4);
    else if (word == kFlashSizeAddr) w = 0xFFFF0000u | Stm32f0Identity::kFlashKiB;
    else if (word == adc::kTsCal1Addr) w = adc.ts_cal1() | uint32_t{adc.vrefint_cal()} << 16;  // 0x1FFFF7BA: VREFINT_CAL
    else if (word == (adc::kTsCal2Addr & ~3u)) w = 0x0000FFFFu | uint32_t{adc.ts_cal2()} << 16;
    else return false;
    return true;
}
}  // namespace

bool Stm32f072::system_read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    const unsigned shift = 8 * (addr & 3u);
    uint32_t w = 0;
    if (!system_word(flash, adc, addr & ~3u, w)) {
        sink_.unmodelled(now, addr, "system memory read outside UID, flash size, ADC calibration and option bytes (bootloader ROM not modelled)");
        value = 0;
        return true;
    }
    value = size == 4 ? w : (w >> shift) & (size == 2 ? 0xFFFFu : 0xFFu);
    return true;
}

// ADC_INx is PA0-PA7, PB0-PB1, PC0-PC5 (DS9826 table 13).
double Stm32f072::adc_pin_v(unsigned ch, Time t) const {
    const unsigned port = ch < 8 ? 0 : ch < 10 ? 1 : 2, pin = ch < 8 ? ch : ch < 10 ? ch - 8 : ch - 10;
    return pin_voltage(port, pin, t);
}

// A pin's voltage: an output drives it to VDDA or 0, else an analog source outside the chip,
// else its pull (a floating pin reads 0 V).
double Stm32f072::pin_voltage(unsigned port, unsigned pin, Time t) const {
    // RM0091 15.3.2: COMP1's SW1 joins PA1 to PA4, so the DAC's output (or PA4's source) is on both.
    if (port == 0 && pin == comp::kInpPin[0] && comp.sw1_closed()) pin = comp::kInm4Pin;
    const Stm32f0Gpio &g = *gpio[port];
    const double vdda = adc.vdda_v();
    // RM0091 14.5.1: an enabled DAC channel drives its pin, DAC_OUT1 PA4 or DAC_OUT2 PA5.
    if (port == 0 && (pin == 4 || pin == 5)) {
        const double v = dac.output_v(pin - 4);
        if (v == v) return v;
    }
    if (g.mode(pin) != gpio::kOutput && analog_in) {
        const double v = analog_in(port, pin, t);
        if (v == v) return v < 0 ? 0.0 : v;
    }
    return g.pin_level(pin) == 1 ? vdda : 0.0;
}

// The DMA's side of the bus: peripheral registers through the models, memory through the host.
bool Stm32f072::dma_read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    if (addr >= 0x40000000u) return read(addr, size, now, value);
    value = 0;
    return host_.mem_read(addr, &value, size);
}

bool Stm32f072::dma_write(uint32_t addr, unsigned size, uint32_t value, Time now) {
    if (addr >= 0x40000000u) return write(addr, size, value, now);
    return host_.mem_write(addr, &value, size);
}

bool Stm32f072::read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    if (addr < 0x40000000u) return system_read(addr, size, now, value);
    if (addr >= kDbgmcuBase && addr < kDbgmcuBase + 0x400) {
        value = addr == kDbgmcuBase ? Stm32f0Identity::kIdcode : 0;  // DBGMCU_IDCODE; freeze bits read 0
        return true;
    }
    const Mapping *m = find(addr);
    if (!m) {
        // RM0091 2.2.2: the reserved areas of the memory map answer with a bus error.
        sink_.guest_error(now, addr, "bus error: read decodes to no peripheral");
        value = 0;
        return false;
    }
    if (!m->block) {
        sink_.unmodelled(now, addr, m->gap_note, m->gap_scope);
        value = 0;
        return true;
    }
    if (m->clocked && !m->clocked()) {
        // RM0091 6.4.6-6.4.8: with its clock not active a peripheral's registers cannot be read
        // or written; here it reads as zero and ignores writes.
        sink_.guest_error(now, addr, std::string(m->name) + " read with its RCC clock disabled");
        value = 0;
        return true;
    }
    const uint32_t offset = addr - m->base;
    const unsigned shift = 8 * (offset & 3u);
    const uint32_t v = m->block->read(offset & ~3u, size, now);
    value = size == 4 ? v : (v >> shift) & (size == 2 ? 0xFFFFu : 0xFFu);
    if (m->block == &rcc) tim14.remap_source_changed(now);  // an oscillator ready or stopped: TIM14's TI1 may follow
    return true;
}

bool Stm32f072::write(uint32_t addr, unsigned size, uint32_t value, Time now) {
    if (addr >= flash::kBase && addr - flash::kBase < flash::kSize) return flash.program(addr - flash::kBase, size, value, now);
    if (addr < 0x40000000u) {  // RM0091 2.2.2, 33: system memory (UID, flash size) is read-only
        sink_.guest_error(now, addr, "write to read-only system memory");
        return true;
    }
    if (addr >= kDbgmcuBase && addr < kDbgmcuBase + 0x400) {
        if (value) sink_.unmodelled(now, addr, "DBGMCU freeze/debug bits not modelled");
        return true;
    }
    const Mapping *m = find(addr);
    if (!m) {
        sink_.guest_error(now, addr, "bus error: write decodes to no peripheral");  // RM0091 2.2.2
        return false;
    }
    if (!m->block) {
        sink_.unmodelled(now, addr, m->gap_note, m->gap_scope);
        return true;
    }
    if (m->clocked && !m->clocked()) {  // RM0091 6.4.6-6.4.8
        sink_.guest_error(now, addr, std::string(m->name) + " written with its RCC clock disabled; ignored");
        return true;
    }
    const uint32_t offset = addr - m->base;
    // Narrow writes land in their byte lanes; the model sees the register with the other lanes zero.
    m->block->write(offset & ~3u, size, value << (8 * (offset & 3u)), now);
    // A pin newly routed to a timer's AF brings its level with it even when IDR does not change
    // (a pin held high, then switched from input to the alternate function).
    if (m->base >= kAhb2Base) route_timer_inputs((m->base - kAhb2Base) >> 10, now);
    if (m->block == gpio[0].get()) {
        comp.inputs_changed(now);  // a pin's mode or output level: an input may have moved
        update_mco(now);           // PA8 to AF0 or away from it
    }
    if (m->block == &syscfg && offset == comp::kCsrOffset) route_comp_outputs(now);  // OUTSEL, EN
    if (m->block == &rcc) {
        update_mco(now);
        tim14.remap_source_changed(now);
        rtc.clock_changed(now);  // RTCEN, RTCSEL, an oscillator on or off: the RTC follows
    }
    return true;
}

bool Stm32f072::peek(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    const Mapping *m = addr >= 0x40000000u ? find(addr) : nullptr;
    if (!m || !m->block || (m->clocked && !m->clocked())) return read(addr, size, now, value);  // reads change nothing there
    const uint32_t offset = addr - m->base;
    const unsigned shift = 8 * (offset & 3u);
    const uint32_t v = m->block->peek(offset & ~3u, now);
    value = size == 4 ? v : (v >> shift) & (size == 2 ? 0xFFFFu : 0xFFu);
    return true;
}

bool Stm32f072::peek_stable(uint32_t addr, unsigned size, Time now, uint32_t &value, Time &until, ReadReport &report) {
    report = {};
    if (addr < 0x40000000u) {  // system memory: constants, or an unmodelled read of the bootloader ROM
        uint32_t w = 0;
        if (!system_word(flash, adc, addr & ~3u, w)) report = {true, true, GapScope::access};
        return peek(addr, size, now, value);
    }
    if (addr >= kDbgmcuBase && addr < kDbgmcuBase + 0x400) return peek(addr, size, now, value);
    const Mapping *m = find(addr);
    if (!m) return false;  // a bus error: the fault is the guest's next step, not a loop
    if (!m->block) {
        report = {true, true, m->gap_scope};
        value = 0;
        return true;
    }
    if (m->clocked && !m->clocked()) {  // the clock comes back only with a write to RCC
        report = {true, false, GapScope::access};
        value = 0;
        return true;
    }
    const uint32_t offset = addr - m->base;
    if (!m->block->read_is_stable(offset & ~3u, now, until)) return false;
    return peek(addr, size, now, value);
}

Stm32f072::BlockAt Stm32f072::block_at(uint32_t addr) const {
    if (addr >= flash::kBase && addr - flash::kBase < flash::kSize) return {"FLASH_ARRAY", flash::kBase};
    if (addr < 0x40000000u) return {"SYSTEM_MEMORY", addr & ~0xFFFu};
    if (addr >= kDbgmcuBase && addr < kDbgmcuBase + 0x400) return {"DBGMCU", kDbgmcuBase};
    if (const Mapping *m = find(addr)) return {m->name, m->base};
    return {"none", addr & ~0x3FFu};
}

}  // namespace hil
