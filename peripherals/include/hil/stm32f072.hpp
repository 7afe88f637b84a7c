// SPDX-License-Identifier: MIT
// The STM32F072RB's peripherals behind the hil-bridge: address and IRQ map
// (RM0091 2.2.2 memory map, 11.1.3 vector table), clock enables, resets.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "hil/i2c_bus.hpp"
#include "hil/periph.hpp"
#include "hil/stm32f0_adc.hpp"
#include "hil/stm32f0_comp.hpp"
#include "hil/stm32f0_crc.hpp"
#include "hil/stm32f0_dac.hpp"
#include "hil/stm32f0_dma.hpp"
#include "hil/stm32f0_exti.hpp"
#include "hil/stm32f0_flash.hpp"
#include "hil/stm32f0_gpio.hpp"
#include "hil/stm32f0_i2c.hpp"
#include "hil/stm32f0_pwr.hpp"
#include "hil/stm32f0_rtc.hpp"
#include "hil/stm32f0_iwdg.hpp"
#include "hil/stm32f0_wwdg.hpp"
#include "hil/stm32f0_rcc.hpp"
#include "hil/spi_bus.hpp"
#include "hil/stm32f0_spi.hpp"
#include "hil/stm32f0_syscfg.hpp"
#include "hil/stm32f0_tim.hpp"
#include "hil/stm32f0_usart.hpp"

namespace hil {

// Wake-up times from the low-power modes, DS9826 "Low-power mode wakeup timings" (typical
// values; the time from the wake-up event to the first instruction, HSI start-up included).
struct LowPowerTiming {
    Time stop_regulator_run = 3'200;        // tWUSTOP, regulator in run mode (LPDS = 0)
    Time stop_regulator_low_power = 7'000;  // tWUSTOP, regulator in low-power mode (LPDS = 1)
    Time standby = 60'000;                  // tWUSTANDBY
};

// NVIC lines of the blocks modelled here (RM0091 table 37).
enum Stm32f072Irq : unsigned {
    kIrqWwdg = 0, kIrqRccCrs = 4, kIrqFlash = 3, kIrqAdcComp = 12, kIrqDma1Ch1 = 9, kIrqDma1Ch2_3 = 10, kIrqDma1Ch4_7 = 11, kIrqTim1BrkUp = 13,
    kIrqTim1Cc = 14, kIrqTim2 = 15, kIrqTim3 = 16, kIrqTim6Dac = 17, kIrqTim7 = 18, kIrqTim14 = 19, kIrqTim15 = 20, kIrqTim16 = 21, kIrqTim17 = 22,
    kIrqI2c1 = 23, kIrqI2c2 = 24, kIrqSpi1 = 25, kIrqSpi2 = 26, kIrqUsart1 = 27, kIrqUsart2 = 28,
    kNmi = 32,  // the core's NMI input (HIL_BRIDGE_IRQ_NMI): the clock security system
};

class Stm32f072 {
public:
    struct Host {
        std::function<void(unsigned line, bool level)> set_irq;
        std::function<void(uint64_t hz)> set_cpu_clock_hz;
        // A reset from inside the chip (watchdog): the host resets the core, then calls system_reset.
        std::function<void(Time, Stm32f0Rcc::ResetCause, const char *why)> request_reset;
        // Guest memory for bus masters (DMA); false on a bus error.
        std::function<bool(uint32_t addr, void *buf, unsigned len)> mem_read;
        std::function<bool(uint32_t addr, const void *buf, unsigned len)> mem_write;
        // Replaces main-flash bytes (offset from flash::kBase): programming and erase.
        std::function<bool(uint32_t offset, const void *buf, unsigned len)> flash_store;
        // Whether the NVIC has interrupt `line` enabled (a pending line wakes the core from WFI
        // only then); unset: every line is.
        std::function<bool(unsigned line)> irq_enabled = {};
    };
    Stm32f072(EventSink &sink, Scheduler &sched, I2cBus &i2c1_bus, Host host, RccTiming rcc_timing = {},
              FlashTiming flash_timing = {}, LowPowerTiming low_power_timing = {});
    // The core went to sleep at `now` (a WFI, or an exception return with SLEEPONEXIT; `wfe`:
    // a WFE, on which QEMU's core does not halt). With SLEEPDEEP (`deep`) the chip enters what
    // PWR_CR selects (RM0091 5.3, table 16): Stop or Standby; without it, Sleep mode, in which
    // every clock runs and nothing here changes.
    void core_sleep(Time now, bool deep, bool wfe);
    enum class LowPower { run, stop, standby };
    LowPower low_power() const { return low_power_; }
    // Bus entry point: false means a bus error (the core takes a HardFault).
    bool read(uint32_t addr, unsigned size, Time now, uint32_t &value);
    bool write(uint32_t addr, unsigned size, uint32_t value, Time now);
    // What a debugger reads at addr: no effect of the read on the models (BusBlock::peek).
    bool peek(uint32_t addr, unsigned size, Time now, uint32_t &value);
    // For the fast-forward of polling loops: whether every read of addr from now until `until`
    // (lowered by the block: BusBlock::read_is_stable) returns `value` and changes nothing but a
    // count of findings; `report` says which finding such a read reports, if any.
    struct ReadReport {
        bool any = false;
        bool unmodelled = false;  // else a guest error
        GapScope scope = GapScope::access;
    };
    bool peek_stable(uint32_t addr, unsigned size, Time now, uint32_t &value, Time &until, ReadReport &report);
    // The block addr decodes to, for reports: its name ("none" if nothing) and base.
    struct BlockAt {
        const char *name;
        uint32_t base;
    };
    BlockAt block_at(uint32_t addr) const;
    // The blocks with an NVIC line of their own (a DMA channel group is one), by their
    // lower-case name: what the irq_stuck and bus_error faults act on.
    struct IrqBlock {
        const char *name;
        uint32_t base;
        unsigned irq;
    };
    static const std::vector<IrqBlock> &irq_blocks();
    static const IrqBlock *irq_block(const std::string &name);
    void system_reset(Time now, Stm32f0Rcc::ResetCause cause);
    // A device on SPI1 or SPI2 as a board wires it: the SPI's SCK, MISO and MOSI on pins routed
    // to their alternate function (STM32F072 datasheet table 14), the chip select on a GPIO pin
    // that the firmware drives as an output (low selects the device). Ports count from 0 (A).
    struct SpiPin {
        unsigned port, pin, af;
    };
    struct SpiWiring {
        unsigned spi;  // 1 or 2
        SpiPin sck, miso, mosi;
        unsigned cs_port, cs_pin;
    };
    void attach_spi(const SpiWiring &wiring, SpiTarget &target);
    // TIMn and USARTn by number (a board file names them so); nullptr for a block not modelled.
    Stm32f0Tim *timer(unsigned n);
    // A timer channel's pin on the STM32F072RB (DS9826 tables 14-15): port (0 = A), pin, AF,
    // timer number and signal ("CH1".."CH4", "CH1N".."CH3N", "ETR", "BKIN"). The same facts as the pins of
    // boards/mcu/stm32f072rb.yaml, kept here because the chip routes its pins without a board
    // file (unit tests, a bare chip); a unit test checks that the two agree.
    struct TimerPin {
        unsigned port, pin, af, tim;
        const char *signal;
    };
    static const std::vector<TimerPin> &timer_pins();
    Stm32f0Usart *usart(unsigned n);
    // The voltage an analog source outside the chip puts on a pin (port from 0 = A), NaN
    // where none does; the ADC's pin channels read it (DS9826 table 13: ADC_IN0-15).
    std::function<double(unsigned port, unsigned pin, Time)> analog_in;
    // The voltage on pin `pin` of `port` as an analog input sees it (the ADC, the comparators).
    double pin_voltage(unsigned port, unsigned pin, Time t) const;
    // What a comparator's output drives on a pin routed to COMPx_OUT (DS9826 table 14: AF7 of
    // PA0, PA6, PA11 for COMP1, PA2, PA7, PA12 for COMP2): 0 or 1, -1 if the pin is not routed to one.
    int comp_out_pin(unsigned port, unsigned pin) const;
    // The clock MCO puts on PA8 (RM0091 6.2.13, 6.4.2): while PA8 is routed to AF0 (MCO), the
    // frequency of the source MCO selects divided by MCOPRE, 0 if none runs; duty 0.5.
    struct PinClock {
        uint64_t hz;
        double duty;
    };
    PinClock pin_clock(unsigned port, unsigned pin) const;
    // The MCO signal inside the chip (what TIM14's TI1 remap sees), whatever PA8 does.
    uint64_t mco_output_hz() const { return mco_hz_; }
    // Lets DMA serve the requests peripherals raise; call after every event.
    void service_dma(Time now) { dma.service(now); }

    // Sink adapter: turns a block-relative offset into the absolute bus address.
    class BlockSink : public EventSink {
    public:
        BlockSink(EventSink &up, uint32_t base) : up_(up), base_(base) {}
        void event(Time t, const char *kind, const std::string &text) override { up_.event(t, kind, text); }
        void guest_error(Time t, uint32_t offset, const std::string &what) override { up_.guest_error(t, base_ + offset, what); }
        void unmodelled(Time t, uint32_t offset, const std::string &what, GapScope scope) override {
            up_.unmodelled(t, base_ + offset, what, scope);
        }
        bool recording() const override { return up_.recording(); }
    private:
        EventSink &up_;
        uint32_t base_;
    };

private:
    struct Mapping {
        uint32_t base;
        uint32_t size;
        BusBlock *block;           // nullptr: known block, not modelled
        const char *name;
        std::function<bool()> clocked;
        std::string gap_note = {};  // of a block not modelled: what its accesses report
        GapScope gap_scope = GapScope::access;
    };
    const Mapping *find(uint32_t addr) const;
    bool dma_read(uint32_t addr, unsigned size, Time now, uint32_t &value);
    bool dma_write(uint32_t addr, unsigned size, uint32_t value, Time now);
    bool system_read(uint32_t addr, unsigned size, Time now, uint32_t &value);

    EventSink &sink_;
    Host host_;
    std::vector<std::unique_ptr<BlockSink>> sinks_;
    // Per DMA channel (0-based), the peripheral requests wired to it with their SYSCFG
    // remap conditions, in the order of RM0091 table 30.
    struct DmaRoute {
        std::function<bool()> when, request;
    };
    std::vector<DmaRoute> dma_routes_[dma::kChannels];
    // The requests whose condition holds for SYSCFG_CFGR1 = dma_routes_cfgr1_, per channel;
    // rebuilt when CFGR1 changes (the DMA polls them after every access).
    std::vector<const std::function<bool()> *> dma_active_[dma::kChannels];
    uint32_t dma_routes_cfgr1_ = ~0u;
    EventSink &sink_at(uint32_t base);

public:
    Stm32f0Rcc rcc;
    Stm32f0Flash flash;
    std::array<std::unique_ptr<Stm32f0Gpio>, 6> gpio;
    Stm32f0I2c i2c1;
    I2cBus i2c2_bus;  // nothing on it on this board: every address NACKs
    Stm32f0I2c i2c2;
    Stm32f0Tim tim1, tim2, tim3, tim14, tim15, tim16, tim17;
    Stm32f0Tim tim6, tim7;  // the basic timers (RM0091 21)
    Stm32f0Usart usart1;
    Stm32f0Usart usart2;  // not wired on this board: what it sends goes nowhere
    Stm32f0Iwdg iwdg;
    Stm32f0Wwdg wwdg;
    Stm32f0Dma dma;
    Stm32f0Crc crc;
    Stm32f0Adc adc;
    Stm32f0Dac dac;
    Stm32f0Spi spi1, spi2;
    Stm32f0Syscfg syscfg;
    Stm32f0Exti exti;
    Stm32f0Pwr pwr;
    Stm32f0Rtc rtc;
    Stm32f0Comp comp;  // COMP1/COMP2, in SYSCFG's page (COMP_CSR)

private:
    void route_exti(Time now);  // GPIO pins to EXTI lines 0-15 through SYSCFG's multiplexers
    // Low-power modes: while the chip is in Stop or Standby the NVIC lines are held back (the
    // core is halted and the lines keep their levels), then given to the NVIC when it wakes.
    void set_line(unsigned line, bool level);
    void release_lines();
    void wake_source(Time t, const char *what);  // a wake-up event of the mode the chip is in
    void wake(Time t);                           // the wake-up time has passed
    void exti_requested(uint32_t lines, Time t); // EXTI lines in interrupt mode fired
    void rtc_output(unsigned line, bool level, Time t);
    void update_wkup_pins(Time t);
    std::function<void(unsigned, bool)> forward_irq_;
    std::array<bool, 33> line_level_{}, line_forwarded_{};
    LowPowerTiming lp_timing_;
    LowPower low_power_ = LowPower::run;
    Time wake_delay_ = 0, sleep_at_ = 0, wake_at_ = kNever;
    Scheduler::Id wake_event_ = 0;
    Scheduler *lp_sched_ = nullptr;
    bool wfe_reported_ = false;
    void wire_conversion_triggers();  // timers' TRGO and TIM1 CC4 to the ADC and DAC
    void route_timer_inputs(unsigned port, Time now);  // pins in a timer's AF to its CHx, ETR, BKIN inputs
    uint64_t tim14_ti1_hz(tim::Ti1Remap source, Time now);  // TIM14_OR TI1_RMP's clocks
    uint64_t mco_hz(Time now);
    // The comparators' outputs to the OUTSEL timer inputs, ORed with the pins routed there.
    void route_comp_outputs(Time now);
    bool comp_selects(unsigned tim, const char *signal) const;
    // MCO: settles the pin's clock after anything that may change it (RCC, GPIOA, an
    // oscillator becoming ready at a time nobody reads RCC): "pin PA8 clock <Hz>" on a change.
    void update_mco(Time now);
    static constexpr Scheduler::Id kNoMcoEvent = ~0u;
    static constexpr unsigned kMcoPin = 8, kMcoAf = 0;  // DS9826 table 14: PA8 AF0 is MCO
    Scheduler *sched_ = nullptr;
    Scheduler::Id mco_event_ = kNoMcoEvent;
    uint64_t mco_hz_ = 0, pa8_hz_ = 0;
    uint64_t hse_hz_;
    struct SpiDevice {
        SpiWiring wiring;
        Stm32f0Spi *spi;
        SpiTarget *target;
        bool selected;
    };
    std::vector<SpiDevice> spi_devices_;
    bool spi_pin_routed(const SpiPin &p) const { return gpio[p.port]->routed(p.pin, p.af); }
    void update_chip_selects(Time now);  // each device's select/deselect from its CS pin
    uint32_t spi_exchange(Stm32f0Spi &spi, Time t, uint32_t mosi, unsigned bits, unsigned mode);
    bool spi_nss_low(unsigned spi) const;  // the hardware NSS input, when its pin is routed

    std::vector<Mapping> map_;
    // Every block is 1 KiB at a 1 KiB boundary: its index in map_ by 1 KiB page, for the
    // APB/AHB1 window (0x40000000-0x400243FF) and the AHB2 GPIO window (0x48000000-0x480017FF);
    // -1 decodes to nothing. find() runs on every bus access.
    static constexpr uint32_t kApbBase = 0x40000000u, kApbPages = 0x91, kAhb2Base = 0x48000000u, kAhb2Pages = 6;
    std::array<int16_t, kApbPages> apb_pages_;
    std::array<int16_t, kAhb2Pages> ahb2_pages_;
    std::vector<Stm32f0Tim *> timers_;
    struct PeripheralReset {
        uint32_t reg;  // RCC AHBRSTR, APB1RSTR or APB2RSTR
        unsigned bit;
        BusBlock *block;
    };
    std::vector<PeripheralReset> resets_;
    std::array<bool, dma::kChannels> dma_level_{};
    bool adc_level_ = false, exti_adc_comp_level_ = false;
    bool tim6_level_ = false, dac_level_ = false;  // the two halves of NVIC line 17 (TIM6_DAC)  // the two halves of NVIC line 12 (ADC_COMP)
    double adc_pin_v(unsigned channel, Time t) const;
};

}  // namespace hil
