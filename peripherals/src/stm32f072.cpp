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
// AHBENR / APB1ENR / APB2ENR bits (RM0091 6.4.6-6.4.8).
enum : unsigned {
    kDmaEn = 0, kCrcEn = 6, kIopaEn = 17,                                                                        // AHBENR
    kTim2En = 0, kTim3En = 1, kTim14En = 8, kWwdgEn = 11, kUsart2En = 17, kSpi2En = 14, kI2c1En = 21, kI2c2En = 22,  // APB1ENR
    kSyscfgEn = 0, kTim1En = 11, kSpi1En = 12, kUsart1En = 14, kTim15En = 16, kTim16En = 17, kTim17En = 18,         // APB2ENR
};
constexpr uint32_t kDbgmcuBase = 0x40015800u;
constexpr uint32_t kUidBase = 0x1FFFF7ACu;
constexpr uint32_t kFlashSizeAddr = 0x1FFFF7CCu;

struct KnownBlock {
    uint32_t base;
    const char *name;
};
// Blocks of the STM32F072 that the models do not implement yet (RM0091 table 1).
constexpr KnownBlock kUnmodelled[] = {
    {0x40001000, "TIM6"}, {0x40001400, "TIM7"},
    {0x40002800, "RTC"},
    {0x40004800, "USART3"}, {0x40004C00, "USART4"},
    {0x40005C00, "USB"}, {0x40006000, "USB_SRAM"}, {0x40006400, "CAN"}, {0x40006C00, "CRS"},
    {0x40007000, "PWR"}, {0x40007400, "DAC"}, {0x40007800, "CEC"}, {0x40012400, "ADC"},
    {0x40024000, "TSC"},
};

// Blocks the bench leaves out (issue 14: USB, CAN, CEC, TSC may stay unmodelled): each is
// reported once for the whole block, not once per access.
constexpr const char *kLeftOut[] = {"USB", "USB_SRAM", "CAN", "CEC", "TSC"};
}  // namespace

const std::vector<Stm32f072::IrqBlock> &Stm32f072::irq_blocks() {
    static const std::vector<IrqBlock> blocks = {
        {"tim1", 0x40012C00, kIrqTim1BrkUp}, {"tim2", 0x40000000, kIrqTim2},   {"tim3", 0x40000400, kIrqTim3},
        {"tim14", 0x40002000, kIrqTim14},    {"tim15", 0x40014000, kIrqTim15}, {"tim16", 0x40014400, kIrqTim16},
        {"tim17", 0x40014800, kIrqTim17},    {"i2c1", 0x40005400, kIrqI2c1},   {"i2c2", 0x40005800, kIrqI2c2},
        {"spi1", 0x40013000, kIrqSpi1},      {"spi2", 0x40003800, kIrqSpi2},   {"usart1", 0x40013800, kIrqUsart1},
        {"usart2", 0x40004400, kIrqUsart2},  {"dma1_ch1", 0x40020000, kIrqDma1Ch1}, {"dma1_ch2_3", 0x40020000, kIrqDma1Ch2_3},
        {"dma1_ch4_7", 0x40020000, kIrqDma1Ch4_7},
    };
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
    default: return nullptr;
    }
}

Stm32f0Usart *Stm32f072::usart(unsigned n) { return n == 1 ? &usart1 : n == 2 ? &usart2 : nullptr; }

EventSink &Stm32f072::sink_at(uint32_t base) {
    sinks_.push_back(std::make_unique<BlockSink>(sink_, base));
    return *sinks_.back();
}

Stm32f072::Stm32f072(EventSink &sink, Scheduler &sched, I2cBus &i2c1_bus, Host host, RccTiming rcc_timing,
                     FlashTiming flash_timing)
    : sink_(sink),
      host_(std::move(host)),
      rcc(sink_at(0x40021000), sched,
          [this](Time now) {
              for (auto *t : timers_) t->clock_changed(now);
              wwdg.clock_changed(now);
              host_.set_cpu_clock_hz(rcc.hclk_hz());
          },
          rcc_timing),
      flash(sink_at(0x40022000), sched, [this](bool l) { host_.set_irq(kIrqFlash, l); },
            FlashArray{[this](uint32_t off, void *buf, unsigned n) { return host_.mem_read(flash::kBase + off, buf, n); },
                       [this](uint32_t off, const void *buf, unsigned n) { return host_.flash_store(off, buf, n); }},
            flash_timing),
      i2c1("I2C1", sink_at(0x40005400), sched, i2c1_bus, [this](bool l) { host_.set_irq(kIrqI2c1, l); },
           [this] { return rcc.i2c1_clk_hz(); }),
      i2c2("I2C2", sink_at(0x40005800), sched, i2c2_bus, [this](bool l) { host_.set_irq(kIrqI2c2, l); },
           [this] { return rcc.pclk_hz(); }),  // I2C2 is clocked by PCLK (RM0091 6.2)
      tim1("TIM1", sink_at(0x40012C00), sched, [this](bool l) { host_.set_irq(kIrqTim1BrkUp, l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim1Shape),
      tim2("TIM2", sink_at(0x40000000), sched, [this](bool l) { host_.set_irq(kIrqTim2, l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim2Shape),
      tim3("TIM3", sink_at(0x40000400), sched, [this](bool l) { host_.set_irq(kIrqTim3, l); },
           [this] { return rcc.timclk_hz(); }, tim::kTim3Shape),
      tim14("TIM14", sink_at(0x40002000), sched, [this](bool l) { host_.set_irq(kIrqTim14, l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim14Shape),
      tim15("TIM15", sink_at(0x40014000), sched, [this](bool l) { host_.set_irq(kIrqTim15, l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim15Shape),
      tim16("TIM16", sink_at(0x40014400), sched, [this](bool l) { host_.set_irq(kIrqTim16, l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim16Shape),
      tim17("TIM17", sink_at(0x40014800), sched, [this](bool l) { host_.set_irq(kIrqTim17, l); },
            [this] { return rcc.timclk_hz(); }, tim::kTim17Shape),
      usart1("USART1", sink_at(0x40013800), sched, [this](bool l) { host_.set_irq(kIrqUsart1, l); },
             [this] { return rcc.usart1_clk_hz(); }),
      usart2("USART2", sink_at(0x40004400), sched, [this](bool l) { host_.set_irq(kIrqUsart2, l); },
             [this] { return rcc.usart2_clk_hz(); }),
      iwdg(sink_at(0x40003000), sched,
           [this](Time t, const char *why) { host_.request_reset(t, Stm32f0Rcc::ResetCause::Iwdg, why); }),
      wwdg(sink_at(0x40002C00), sched, [this](bool l) { host_.set_irq(kIrqWwdg, l); }, [this] { return rcc.pclk_hz(); },
           [this](Time t, const char *why) { host_.request_reset(t, Stm32f0Rcc::ResetCause::Wwdg, why); }),
      dma(sink_at(0x40020000),
          DmaBus{[this](uint32_t a, unsigned n, Time t, uint32_t &v) { return dma_read(a, n, t, v); },
                 [this](uint32_t a, unsigned n, uint32_t v, Time t) { return dma_write(a, n, v, t); }},
          [this](unsigned ch, bool level) {
              // RM0091 table 37: channel 1 alone, 2-3 and 4-7 share a line.
              dma_level_[ch] = level;
              const unsigned line = ch == 0 ? kIrqDma1Ch1 : ch <= 2 ? kIrqDma1Ch2_3 : kIrqDma1Ch4_7;
              const unsigned lo = ch == 0 ? 0 : ch <= 2 ? 1 : 3, hi = ch == 0 ? 0 : ch <= 2 ? 2 : 6;
              bool any = false;
              for (unsigned c = lo; c <= hi; ++c) any = any || dma_level_[c];
              host_.set_irq(line, any);
          }),
      crc(sink_at(crc::kBase)),
      spi1("SPI1", sink_at(0x40013000), sched, [this](bool l) { host_.set_irq(kIrqSpi1, l); }, [this] { return rcc.pclk_hz(); }),
      spi2("SPI2", sink_at(0x40003800), sched, [this](bool l) { host_.set_irq(kIrqSpi2, l); }, [this] { return rcc.pclk_hz(); }),
      syscfg(sink_at(0x40010000)),
      exti(sink_at(0x40010400), [this](unsigned line, bool level) { host_.set_irq(line, level); }) {
    tim1.split_cc_irq([this](bool l) { host_.set_irq(kIrqTim1Cc, l); });
    rcc.irq = [this](bool l) { host_.set_irq(kIrqRccCrs, l); };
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
    map_.push_back({0x40020000, 0x400, &dma, "DMA1", [this] { return rcc.enabled_ahb(kDmaEn); }});
    map_.push_back({crc::kBase, 0x400, &crc, "CRC", [this] { return rcc.enabled_ahb(kCrcEn); }});
    for (int p = 0; p < 6; ++p) {
        const uint32_t base = 0x48000000u + 0x400u * static_cast<uint32_t>(p);
        gpio[p] = std::make_unique<Stm32f0Gpio>(sink_at(base), static_cast<char>('A' + p));
        const unsigned bit = kIopaEn + static_cast<unsigned>(p);
        map_.push_back({base, 0x400, gpio[p].get(), gpio[p]->name(), [this, bit] { return rcc.enabled_ahb(bit); }});
        gpio[p]->on_input_change = [this](Time t, uint32_t) {
            route_exti(t);
            update_chip_selects(t);
        };
    }
    syscfg.on_exti_mux = [this](Time t) { route_exti(t); };
    map_.push_back({0x40010000, 0x400, &syscfg, "SYSCFG", [this] { return rcc.enabled_apb2(kSyscfgEn); }});
    map_.push_back({0x40010400, 0x400, &exti, "EXTI", nullptr});  // no clock enable of its own (RM0091 6.4.7)
    map_.push_back({0x40021000, 0x400, &rcc, "RCC", nullptr});
    map_.push_back({0x40022000, 0x400, &flash, "FLASH", nullptr});
    const struct { Stm32f0Tim *tim; uint32_t base; bool apb2; unsigned bit; } timers[] = {
        {&tim1, 0x40012C00, true, kTim1En}, {&tim2, 0x40000000, false, kTim2En}, {&tim3, 0x40000400, false, kTim3En},
        {&tim14, 0x40002000, false, kTim14En}, {&tim15, 0x40014000, true, kTim15En},
        {&tim16, 0x40014400, true, kTim16En}, {&tim17, 0x40014800, true, kTim17En},
    };
    for (const auto &t : timers) {
        const bool apb2 = t.apb2;
        const unsigned bit = t.bit;
        map_.push_back({t.base, 0x400, t.tim, t.tim->name(),
                        [this, apb2, bit] { return apb2 ? rcc.enabled_apb2(bit) : rcc.enabled_apb1(bit); }});
        timers_.push_back(t.tim);
        timer_resets_.push_back({apb2 ? rcc::APB2RSTR : rcc::APB1RSTR, bit, t.tim});
    }
    map_.push_back({0x40005400, 0x400, &i2c1, "I2C1", [this] { return rcc.enabled_apb1(kI2c1En); }});
    map_.push_back({0x40005800, 0x400, &i2c2, "I2C2", [this] { return rcc.enabled_apb1(kI2c2En); }});
    map_.push_back({0x40004400, 0x400, &usart2, "USART2", [this] { return rcc.enabled_apb1(kUsart2En); }});
    map_.push_back({0x40013000, 0x400, &spi1, "SPI1", [this] { return rcc.enabled_apb2(kSpi1En); }});
    map_.push_back({0x40003800, 0x400, &spi2, "SPI2", [this] { return rcc.enabled_apb1(kSpi2En); }});
    for (unsigned n : {1u, 2u}) {
        Stm32f0Spi &spi = n == 1 ? spi1 : spi2;
        spi.nss_input_low = [this, n] { return spi_nss_low(n); };
    }
    map_.push_back({0x40013800, 0x400, &usart1, "USART1", [this] { return rcc.enabled_apb2(kUsart1En); }});
    map_.push_back({0x40003000, 0x400, &iwdg, "IWDG", nullptr});  // clocked by LSI, not gated by RCC
    map_.push_back({0x40002C00, 0x400, &wwdg, "WWDG", [this] { return rcc.enabled_apb1(kWwdgEn); }});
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
        for (const auto &r : timer_resets_)
            if (r.reg == reg && r.bit == bit) r.tim->reset(now);
        if (reg == rcc::APB1RSTR && bit == kI2c1En) i2c1.reset(now);
        else if (reg == rcc::APB1RSTR && bit == kI2c2En) i2c2.reset(now);
        else if (reg == rcc::APB1RSTR && bit == kUsart2En) usart2.reset(now);
        else if (reg == rcc::APB2RSTR && bit == kUsart1En) usart1.reset(now);
        else if (reg == rcc::APB2RSTR && bit == kSpi1En) spi1.reset(now);
        else if (reg == rcc::APB1RSTR && bit == kSpi2En) spi2.reset(now);
        else if (reg == rcc::APB2RSTR && bit == kSyscfgEn) { syscfg.reset(now); route_exti(now); }
        else if (reg == rcc::APB1RSTR && bit == kWwdgEn) wwdg.reset(now);
        else if (reg == rcc::AHBRSTR && bit >= kIopaEn && bit < kIopaEn + 6) gpio[bit - kIopaEn]->reset(now);
    };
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
    syscfg.reset(now);
    exti.reset(now);
    route_exti(now);
    rcc.system_reset(now, cause);
}

bool Stm32f072::system_read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    // System memory: unique ID (RM0091 33.1) and flash size (33.2), read-only.
    const uint32_t word = addr & ~3u;
    const unsigned shift = 8 * (addr & 3u);
    uint32_t w = 0;
    if (word >= kUidBase && word < kUidBase + 12) w = Stm32f0Identity::kUid[(word - kUidBase) / 4];
    else if (word >= flash::kOptionBytesBase && word < flash::kOptionBytesBase + 4 * flash::kOptionWords)
        w = flash.option_word((word - flash::kOptionBytesBase) / 4);
    else if (word == kFlashSizeAddr) w = 0xFFFF0000u | Stm32f0Identity::kFlashKiB;
    else {
        sink_.unmodelled(now, addr, "system memory read outside UID, flash size and option bytes (bootloader ROM not modelled)");
        value = 0;
        return true;
    }
    value = size == 4 ? w : (w >> shift) & (size == 2 ? 0xFFFFu : 0xFFu);
    return true;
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

Stm32f072::BlockAt Stm32f072::block_at(uint32_t addr) const {
    if (addr >= flash::kBase && addr - flash::kBase < flash::kSize) return {"FLASH_ARRAY", flash::kBase};
    if (addr < 0x40000000u) return {"SYSTEM_MEMORY", addr & ~0xFFFu};
    if (addr >= kDbgmcuBase && addr < kDbgmcuBase + 0x400) return {"DBGMCU", kDbgmcuBase};
    if (const Mapping *m = find(addr)) return {m->name, m->base};
    return {"none", addr & ~0x3FFu};
}

}  // namespace hil
