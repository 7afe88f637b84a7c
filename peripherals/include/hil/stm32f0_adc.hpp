// SPDX-License-Identifier: MIT
// STM32F0 12-bit analog-to-digital converter (ADC), RM0091 section 13, with the
// temperature sensor, VREFINT and VBAT channels and their factory calibration
// values (DS9826 3.10; the ADC, VREFINT and temperature sensor characteristics of section 6.3;
// table numbers left out: they move between revisions).
#pragma once
#include <array>

#include "hil/periph.hpp"

namespace hil {

namespace adc {
constexpr uint32_t kBase = 0x40012400u;  // RM0091 2.2.2, APB
enum Offset : uint32_t {
    ISR = 0x00, IER = 0x04, CR = 0x08, CFGR1 = 0x0C, CFGR2 = 0x10, SMPR = 0x14, TR = 0x20, CHSELR = 0x28, DR = 0x40,
    CCR = 0x308,
};
// ADC_ISR (13.12.1), reset 0: the flags, rc_w1
constexpr Field ADRDY{0, 1, Access::rc_w1}, EOSMP{1, 1, Access::rc_w1}, EOC{2, 1, Access::rc_w1},
    EOSEQ{3, 1, Access::rc_w1}, OVR{4, 1, Access::rc_w1}, AWD{7, 1, Access::rc_w1};
constexpr Field kIsrFields[] = {ADRDY, EOSMP, EOC, EOSEQ, OVR, AWD};
// ADC_IER (13.12.2), rw, reset 0: each flag's enable at the flag's bit
constexpr Field ADRDYIE{0}, EOSMPIE{1}, EOCIE{2}, EOSEQIE{3}, OVRIE{4}, AWDIE{7};
constexpr Field kIerFields[] = {ADRDYIE, EOSMPIE, EOCIE, EOSEQIE, OVRIE, AWDIE};
// ADC_CR (13.12.3), reset 0: all rs (hardware clears them)
constexpr Field ADEN{0, 1, Access::rs}, ADDIS{1, 1, Access::rs}, ADSTART{2, 1, Access::rs}, ADSTP{4, 1, Access::rs},
    ADCAL{31, 1, Access::rs};
constexpr Field kCrFields[] = {ADEN, ADDIS, ADSTART, ADSTP, ADCAL};
// ADC_CFGR1 (13.12.4), all rw, reset 0
constexpr Field DMAEN{0}, DMACFG{1}, SCANDIR{2}, RES{3, 2}, ALIGN{5}, EXTSEL{6, 3}, EXTEN{10, 2}, OVRMOD{12},
    CONT{13}, WAIT{14}, AUTOFF{15}, DISCEN{16}, AWDSGL{22}, AWDEN{23}, AWDCH{26, 5};
constexpr Field kCfgr1Fields[] = {DMAEN, DMACFG, SCANDIR, RES,    ALIGN,  EXTSEL, EXTEN, OVRMOD,
                                  CONT,  WAIT,   AUTOFF,  DISCEN, AWDSGL, AWDEN,  AWDCH};
// ADC_CFGR2 (13.12.5), rw, reset 0: the clock: 0 the asynchronous HSI14, 1 PCLK/2, 2 PCLK/4.
constexpr Field CKMODE{30, 2}, kCfgr2Fields[] = {CKMODE};
constexpr Field SMP{0, 3}, kSmprFields[] = {SMP};  // ADC_SMPR (13.12.6): SMP[2:0] rw
// ADC_TR (13.12.7), rw, reset 0x0FFF0000: LT[11:0], HT[11:0]
constexpr Field LT{0, 12}, HT{16, 12, Access::rw, 0xFFF}, kTrFields[] = {LT, HT};
constexpr unsigned kChannels = 19;  // 0-15 the pins, 16 the temperature sensor, 17 VREFINT, 18 VBAT/2
constexpr unsigned kChTemp = 16, kChVrefint = 17, kChVbat = 18;
constexpr auto kChselrFields = repeat<kChannels>(Field{0});  // ADC_CHSELR (13.12.8): CHSELx rw
constexpr Field kDrFields[] = {{0, 16, Access::r}};           // ADC_DR (13.12.9): DATA[15:0] r
constexpr Field CALFACT{0, 7};  // what DR holds after a calibration (13.4.1)
// ADC_CCR (13.12.11), rw, reset 0
constexpr Field VREFEN{22}, TSEN{23}, VBATEN{24}, kCcrFields[] = {VREFEN, TSEN, VBATEN};
constexpr Reg kIsr = reg("ADC_ISR", ISR, kIsrFields), kIer = reg("ADC_IER", IER, kIerFields), kCr = reg("ADC_CR", CR, kCrFields),
              kCfgr1 = reg("ADC_CFGR1", CFGR1, kCfgr1Fields), kCfgr2 = reg("ADC_CFGR2", CFGR2, kCfgr2Fields),
              kSmpr = reg("ADC_SMPR", SMPR, kSmprFields), kTr = reg("ADC_TR", TR, kTrFields),
              kChselr = reg("ADC_CHSELR", CHSELR, kChselrFields), kDr = reg("ADC_DR", DR, kDrFields),
              kCcr = reg("ADC_CCR", CCR, kCcrFields);

// System memory (DS9826 3.10.1 temperature sensor, 3.10.2 VREFINT): calibration values written in the factory at
// VDDA = 3.3 V, the temperature sensor's at 30 and 110 degC, VREFINT's at 30 degC.
constexpr uint32_t kTsCal1Addr = 0x1FFFF7B8u, kVrefintCalAddr = 0x1FFFF7BAu, kTsCal2Addr = 0x1FFFF7C2u;
constexpr double kCalVddaV = 3.3, kCalT1C = 30.0, kCalT2C = 110.0;
}  // namespace adc

// The chip's own analog references (DS9826's VREFINT and temperature sensor tables): what this
// die's VREFINT and temperature sensor put out. Within the datasheet's spread; the
// factory calibration values in system memory are this die's own conversions of them.
struct AdcSilicon {
    double vrefint_v = 1.23;       // VREFINT, 1.20 .. 1.25 V (typ 1.23)
    double ts_v30_v = 1.43;        // V30, sensor output at 30 degC, 1.34 .. 1.52 V
    double ts_slope_v_per_c = 0.0043;  // Avg_Slope, 4.0 .. 4.6 mV/degC (the output falls with temperature)
    unsigned calibration_factor = 0x3C;  // CALFACT the self-calibration leaves in DR[6:0] (13.4.1)
    Time power_up = 1'000;         // tSTAB, ADEN to ADRDY (and AUTOFF's wake-up): 1 us (DS9826, ADC characteristics)
    unsigned calibration_cycles = 83;  // tCAL in ADC clock cycles (DS9826, ADC characteristics)
};

// What the ADC's inputs see at a time: the supply, the die, and each pin channel's voltage.
struct AdcInputs {
    std::function<double()> vdda_v = [] { return 3.3; };  // VREF+ = VDDA on the 64-pin package
    std::function<double()> vbat_v = [] { return 3.3; };
    std::function<double()> die_temperature_c = [] { return 25.0; };
    std::function<double(unsigned channel, Time)> pin_v;  // channels 0-15; nullptr: 0 V
};

class Stm32f0Adc : public TimedBlock {
public:
    // clock(ckmode): the frequency of the ADC clock CKMODE selects (0: none runs).
    Stm32f0Adc(EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t(uint32_t ckmode)> clock,
               AdcInputs inputs = {}, AdcSilicon silicon = {});
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    uint32_t peek(uint32_t offset, Time now) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;

    // The factory calibration half-words at adc::kTsCal1Addr, kVrefintCalAddr, kTsCal2Addr.
    uint16_t ts_cal1() const { return code_at(temperature_v(adc::kCalT1C), adc::kCalVddaV, 12); }
    uint16_t ts_cal2() const { return code_at(temperature_v(adc::kCalT2C), adc::kCalVddaV, 12); }
    uint16_t vrefint_cal() const { return code_at(silicon_.vrefint_v, adc::kCalVddaV, 12); }
    // The conversion of `volts` with VREF+ at `vref` to `bits` bits: an ideal converter,
    // floor(V / VREF+ * 2^bits), clamped to the range.
    static uint16_t code_at(double volts, double vref, unsigned bits);

    double vdda_v() const { return inputs_.vdda_v(); }
    double vrefint_v() const { return silicon_.vrefint_v; }  // this die's VREFINT (the comparators' reference too)
    // External trigger TRGx (EXTSEL, the external triggers of 13.6.1) pulsed at t.
    void external_trigger(unsigned trg, Time t);
    // Whether an edge on TRGx would start a conversion now (the source need not raise it otherwise),
    // and the hook told when that may have changed (the ADC armed, stopped, reconfigured or reset).
    bool listens_to(unsigned trg) const;
    std::function<void(Time)> on_listening_changed;
    // DMA request (13.5.5): a conversion's data waits in DR; cleared by the DMA's read of DR.
    bool dma_request() const { return dma_pending_; }
    // The DMA channel serving the ADC reached the end of its transfer (DMA_EOT).
    void dma_end_of_transfer() { dma_done_ = adc::DMAEN.on(cfgr1_) && !adc::DMACFG.on(cfgr1_); }

private:
    enum class State { off, powering_up, ready, calibrating };
    void on_event(Time t) override;
    void update_irq();
    uint64_t adc_hz() const { return clock_(adc::CKMODE.get(cfgr2_)); }
    double temperature_v(double celsius) const { return silicon_.ts_v30_v - silicon_.ts_slope_v_per_c * (celsius - 30.0); }
    double channel_v(unsigned ch, Time t);
    unsigned resolution_bits() const { return 12 - 2 * adc::RES.get(cfgr1_); }
    Time cycles(double n) const;
    void start(Time now);             // a trigger: begin the next conversion of the sequence
    void begin_conversion(Time now);  // sample channel_ of the sequence from now
    void end_conversion(Time t);
    void stop(Time now);  // ADSTP, ADDIS or reset: abandon the sequence
    bool next_channel(bool first);    // channel_ to the next selected one; false past the end
    void report(Time now, uint32_t offset, const std::string &what) { sink_.guest_error(now, offset, what); }
    void listening_changed(Time now) {
        if (on_listening_changed) on_listening_changed(now);
    }

    std::function<uint64_t(uint32_t)> clock_;
    AdcInputs inputs_;
    AdcSilicon silicon_;
    uint32_t isr_ = adc::kIsr.reset(), ier_ = adc::kIer.reset(), cfgr1_ = adc::kCfgr1.reset(), cfgr2_ = adc::kCfgr2.reset();
    uint32_t smpr_ = adc::kSmpr.reset(), tr_ = adc::kTr.reset(), chselr_ = adc::kChselr.reset(), dr_ = adc::kDr.reset();
    uint32_t ccr_ = adc::kCcr.reset();
    State state_ = State::off;
    bool adstart_ = false;
    bool converting_ = false;    // a conversion runs: sampled at sample_at_, ends at event time
    bool sampled_ = false;       // its EOSMP has been raised
    bool wait_dr_ = false;       // WAIT: the next conversion waits for DR to be read
    bool dma_pending_ = false, dma_done_ = false;
    bool sequence_started_ = false;  // channel_ is inside a sequence (DISCEN resumes it)
    int channel_ = -1;
    Time sample_at_ = 0, end_at_ = kNever, ready_at_ = kNever;
    uint16_t sample_ = 0;
    uint32_t warned_ = 0;  // bits 0-2: internal channel converted unconnected; 3-5: sampled too briefly (reported once)
};

}  // namespace hil
