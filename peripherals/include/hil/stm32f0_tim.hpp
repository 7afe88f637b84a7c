// SPDX-License-Identifier: MIT
// STM32F0 timers with capture/compare channels: TIM1 (RM0091 section 17),
// TIM2/TIM3 (18), TIM14 (19), TIM15/TIM16/TIM17 (20). One model; what an
// instance has (channels, counter width, counting modes, RCR, BDTR, complementary
// outputs, the writable bits of each register) is the data in its tim::Shape.
#pragma once
#include <array>

#include "hil/periph.hpp"

namespace hil {

namespace tim {
enum Offset : uint32_t {
    CR1 = 0x00, CR2 = 0x04, SMCR = 0x08, DIER = 0x0C, SR = 0x10, EGR = 0x14, CCMR1 = 0x18, CCMR2 = 0x1C,
    CCER = 0x20, CNT = 0x24, PSC = 0x28, ARR = 0x2C, RCR = 0x30, CCR1 = 0x34, CCR2 = 0x38, CCR3 = 0x3C,
    CCR4 = 0x40, BDTR = 0x44, DCR = 0x48, DMAR = 0x4C, OR = 0x50,
};
// TIMx_CR1 (17.4.1, 18.4.1, 19.4.1, 20.5.1)
constexpr Field CEN{0}, UDIS{1}, URS{2}, OPM{3}, DIR{4}, CMS{5, 2}, ARPE{7}, CKD{8, 2};
// TIMx_CR2 (17.4.2, 18.4.2, 20.5.2)
constexpr Field CCPC{0}, CCUS{2}, CCDS{3}, MMS{4, 3}, TI1S{7}, OIS1{8}, OIS1N{9}, OIS2{10}, OIS2N{11}, OIS3{12},
    OIS3N{13}, OIS4{14};
// TIMx_SMCR (17.4.3, 18.4.3, 20.5.3)
constexpr Field SMS{0, 3}, TS{4, 3}, MSM{7}, ETF{8, 4}, ETPS{12, 2}, ECE{14}, ETP{15};
// TIMx_DIER (17.4.4, 18.4.4, 19.4.2, 20.5.4); channel x's CCxIE is CC1IE's bit + x - 1, CCxDE likewise
constexpr Field UIE{0}, CC1IE{1}, COMIE{5}, TIE{6}, BIE{7}, UDE{8}, CC1DE{9}, COMDE{13}, TDE{14};
// TIMx_SR (17.4.5, 18.4.5, 19.4.3, 20.5.5), rc_w0; CCxIF and CCxOF step like CC1IE
constexpr Field UIF{0}, CC1IF{1}, COMIF{5}, TIF{6}, BIF{7}, CC1OF{9};
// TIMx_EGR (17.4.6, 18.4.6, 19.4.4, 20.5.6), write-only
constexpr Field UG{0}, CC1G{1}, COMG{5}, TG{6}, BG{7};
// TIMx_CCMRx output-compare fields for the first channel of the pair (+8 bits for the second)
constexpr Field CCS{0, 2}, OCFE{2}, OCPE{3}, OCM{4, 3}, OCCE{7};
// TIMx_CCMRx input-capture fields (17.4.7, 18.4.7): the same byte with CCxS != 00
constexpr Field ICPSC{2, 2}, ICF{4, 4};
// TIMx_CCER per channel (+4 bits per channel)
constexpr Field CCE{0}, CCP{1}, CCNE{2}, CCNP{3};
// TIMx_RCR (17.4.13), TIMx_BDTR (17.4.18), TIMx_DCR (17.4.19), TIM14_OR (19.4.11); TIM15-17 alike (20.5, 20.6)
constexpr Field REP{0, 8};
constexpr Field DTG{0, 8}, LOCK{8, 2}, OSSI{10}, OSSR{11}, BKE{12}, BKP{13}, AOE{14}, MOE{15};
constexpr Field DBA{0, 5}, DBL{8, 5};
constexpr Field TI1_RMP{0, 2};
enum OcMode : uint32_t { kFrozen = 0, kActiveOnMatch = 1, kInactiveOnMatch = 2, kToggle = 3,
                         kForceInactive = 4, kForceActive = 5, kPwm1 = 6, kPwm2 = 7 };
enum CenterMode : uint32_t { kEdgeAligned = 0, kCenter1 = 1, kCenter2 = 2, kCenter3 = 3 };
// CCxS (18.4.7): output, or the input ICx is mapped on: its own TIx, the other TI of the pair, TRC.
enum CaptureSelect : uint32_t { kCcOutput = 0, kCcDirect = 1, kCcIndirect = 2, kCcTrc = 3 };
// SMCR SMS (18.4.3) and TS (the trigger input TRGI).
enum SlaveMode : uint32_t { kSlaveOff = 0, kEncoder1 = 1, kEncoder2 = 2, kEncoder3 = 3, kSlaveReset = 4,
                            kSlaveGated = 5, kSlaveTrigger = 6, kExternalClock1 = 7 };
enum TriggerSelect : uint32_t { kItr0 = 0, kItr3 = 3, kTi1fEd = 4, kTi1fp1 = 5, kTi2fp2 = 6, kEtrf = 7 };
// CR2 MMS (18.4.2): what TRGO carries.
enum MasterMode : uint32_t { kMmsReset = 0, kMmsEnable = 1, kMmsUpdate = 2, kMmsComparePulse = 3, kMmsOc1Ref = 4 };
// TIM14_OR TI1_RMP (19.4.11): what TIM14's TI1 is.
enum Ti1Remap : uint32_t { kTi1Gpio = 0, kTi1RtcClk = 1, kTi1HseDiv32 = 2, kTi1Mco = 3 };

// DMA request lines (DIER UDE and CCxDE): the index dma_request() takes.
enum DmaLine : unsigned { kDmaUpdate = 0, kDmaCc1 = 1, kDmaCc2 = 2, kDmaCc3 = 3, kDmaCc4 = 4 };

// Channel `ch` (0-based) of a per-channel field whose channels sit `stride` bits apart.
constexpr Field nth(Field first, unsigned ch, unsigned stride) { return Field{first.shift + ch * stride, first.width}; }
// The bits of the named fields together.
template <typename... F>
constexpr uint32_t bits(F... f) { return (f.mask() | ... | 0u); }
// The bits of `first` (one channel's fields) repeated for `n` channels, `stride` bits apart.
constexpr uint32_t per_channel(uint32_t first, unsigned n, unsigned stride) {
    uint32_t m = 0;
    for (unsigned i = 0; i < n; ++i) m |= first << (i * stride);
    return m;
}

// What one timer instance has. Writable bits per register; 0 marks a register the
// instance does not have (its offset reads and writes as reserved).
struct Shape {
    unsigned channels;       // capture/compare channels: 4, 2 or 1
    uint32_t counter_max;    // CNT, ARR and CCRx width: 0xFFFF, or 0xFFFFFFFF on TIM2
    unsigned complementary;  // channels 1..n that also drive a complementary output CHxN
    uint32_t cr1, cr2, smcr, dier, sr, egr, ccer, rcr, bdtr, dcr, opt;  // opt: TIMx_OR
};

// Register layouts shared by several instances (the RM0091 register maps closing 17.4, 18.4, 19.4, 20.5, 20.6).
constexpr uint32_t kCr1UpDown = bits(CEN, UDIS, URS, OPM, DIR, CMS, ARPE, CKD);  // TIM1, TIM2, TIM3
constexpr uint32_t kCr1UpOnly = bits(CEN, UDIS, URS, OPM, ARPE, CKD);            // TIM15/16/17: DIR, CMS reserved
constexpr uint32_t kCr1Tim14 = bits(CEN, UDIS, URS, ARPE, CKD);                  // no OPM either
constexpr uint32_t kSmcrFull = bits(SMS, TS, MSM, ETF, ETPS, ECE, ETP);
constexpr uint32_t kDcr = bits(DBA, DBL);
constexpr uint32_t kBdtr = bits(DTG, LOCK, OSSI, OSSR, BKE, BKP, AOE, MOE);
constexpr uint32_t kCcerGeneral = bits(CCE, CCP, CCNP);       // a channel without CHxN
constexpr uint32_t kCcerComplementary = bits(CCE, CCP, CCNE, CCNP);
constexpr uint32_t cc_bits(Field cc1, unsigned n) { return per_channel(cc1.mask(), n, 1); }

constexpr Shape kTim1Shape{
    .channels = 4, .counter_max = 0xFFFF, .complementary = 3, .cr1 = kCr1UpDown,
    .cr2 = bits(CCPC, CCUS, CCDS, MMS, TI1S, OIS1, OIS1N, OIS2, OIS2N, OIS3, OIS3N, OIS4), .smcr = kSmcrFull,
    .dier = bits(UIE, COMIE, TIE, BIE, UDE, COMDE, TDE) | cc_bits(CC1IE, 4) | cc_bits(CC1DE, 4),
    .sr = bits(UIF, COMIF, TIF, BIF) | cc_bits(CC1IF, 4) | cc_bits(CC1OF, 4),
    .egr = bits(UG, COMG, TG, BG) | cc_bits(CC1G, 4),
    .ccer = per_channel(kCcerComplementary, 3, 4) | bits(nth(CCE, 3, 4), nth(CCP, 3, 4)),
    .rcr = REP.mask(), .bdtr = kBdtr, .dcr = kDcr, .opt = 0};
constexpr Shape kTim3Shape{
    .channels = 4, .counter_max = 0xFFFF, .complementary = 0, .cr1 = kCr1UpDown, .cr2 = bits(CCDS, MMS, TI1S),
    .smcr = kSmcrFull, .dier = bits(UIE, TIE, UDE, TDE) | cc_bits(CC1IE, 4) | cc_bits(CC1DE, 4),
    .sr = bits(UIF, TIF) | cc_bits(CC1IF, 4) | cc_bits(CC1OF, 4), .egr = bits(UG, TG) | cc_bits(CC1G, 4),
    .ccer = per_channel(kCcerGeneral, 4, 4), .rcr = 0, .bdtr = 0, .dcr = kDcr, .opt = 0};
constexpr Shape kTim2Shape{  // TIM3's layout with a 32-bit counter (RM0091 18.1)
    .channels = 4, .counter_max = 0xFFFFFFFFu, .complementary = 0, .cr1 = kCr1UpDown, .cr2 = kTim3Shape.cr2,
    .smcr = kSmcrFull, .dier = kTim3Shape.dier, .sr = kTim3Shape.sr, .egr = kTim3Shape.egr, .ccer = kTim3Shape.ccer,
    .rcr = 0, .bdtr = 0, .dcr = kDcr, .opt = 0};
constexpr Shape kTim14Shape{
    .channels = 1, .counter_max = 0xFFFF, .complementary = 0, .cr1 = kCr1Tim14, .cr2 = 0, .smcr = 0,
    .dier = bits(UIE, CC1IE), .sr = bits(UIF, CC1IF, CC1OF), .egr = bits(UG, CC1G), .ccer = kCcerGeneral,
    .rcr = 0, .bdtr = 0, .dcr = 0, .opt = TI1_RMP.mask()};
constexpr Shape kTim15Shape{
    .channels = 2, .counter_max = 0xFFFF, .complementary = 1, .cr1 = kCr1UpOnly,
    .cr2 = bits(CCPC, CCUS, CCDS, MMS, OIS1, OIS1N, OIS2), .smcr = bits(SMS, TS, MSM),
    .dier = bits(UIE, COMIE, TIE, BIE, UDE, TDE) | cc_bits(CC1IE, 2) | cc_bits(CC1DE, 2),
    .sr = bits(UIF, COMIF, TIF, BIF) | cc_bits(CC1IF, 2) | cc_bits(CC1OF, 2),
    .egr = bits(UG, COMG, TG, BG) | cc_bits(CC1G, 2), .ccer = kCcerComplementary | (kCcerGeneral << 4),
    .rcr = REP.mask(), .bdtr = kBdtr, .dcr = kDcr, .opt = 0};
constexpr Shape kTim16Shape{
    .channels = 1, .counter_max = 0xFFFF, .complementary = 1, .cr1 = kCr1UpOnly,
    .cr2 = bits(CCPC, CCUS, CCDS, OIS1, OIS1N), .smcr = 0,
    .dier = bits(UIE, CC1IE, COMIE, TIE, BIE, UDE, CC1DE, TDE), .sr = bits(UIF, CC1IF, COMIF, TIF, BIF, CC1OF),
    .egr = bits(UG, CC1G, COMG, TG, BG), .ccer = kCcerComplementary, .rcr = REP.mask(), .bdtr = kBdtr,
    .dcr = kDcr, .opt = 0};
constexpr Shape kTim17Shape = kTim16Shape;  // RM0091 20: TIM16 and TIM17 are the same block
constexpr Shape kTim6Shape{  // RM0091 21: the basic timers TIM6 and TIM7, no channels, TRGO for the DAC
    .channels = 0, .counter_max = 0xFFFF, .complementary = 0, .cr1 = bits(CEN, UDIS, URS, OPM, ARPE), .cr2 = MMS.mask(),
    .smcr = 0, .dier = bits(UIE, UDE), .sr = UIF.mask(), .egr = UG.mask(), .ccer = 0, .rcr = 0, .bdtr = 0, .dcr = 0,
    .opt = 0};
}  // namespace tim

// The waveform a channel puts on its pin: what a logic analyser measures.
struct PwmWave {
    double period_s = 0;  // 0: no signal (counter stopped or output disabled)
    double high_s = 0;    // time the pin is high in each period
    // From the moment the wave is reported to its first rising edge, in [0, period_s): where
    // the counter is in its period then. Not part of ==: a wave is the same wave whatever
    // the moment it is looked at.
    double rise_s = 0;
    bool operator==(const PwmWave &o) const { return period_s == o.period_s && high_s == o.high_s; }
    bool operator!=(const PwmWave &o) const { return !(*this == o); }
};

class Stm32f0Tim : public TimedBlock {
public:
    // `irq` is the instance's NVIC line; on TIM1 it carries break, update, trigger and
    // COM, and split_cc_irq() gives the capture/compare flags their own line.
    Stm32f0Tim(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> kernel_hz,
               const tim::Shape &shape = tim::kTim3Shape);
    uint32_t read(uint32_t offset, unsigned size, Time now) override;
    bool read_is_stable(uint32_t offset, Time now, Time &until) override;
    void write(uint32_t offset, unsigned size, uint32_t value, Time now) override;
    void reset(Time now) override;
    // TIM1_CC (RM0091 vector table, IRQ 14): CCxIF & CCxIE drive `cc_irq` instead of `irq`.
    void split_cc_irq(IrqFn cc_irq);
    // The kernel clock is about to change: settle at the old rate, then go on at the new
    // one, the prescaler keeping the periods it has counted in its step.
    void clock_changed(Time now);
    const tim::Shape &shape() const { return shape_; }
    PwmWave wave(unsigned ch) const { return wave_[ch]; }
    PwmWave complementary_wave(unsigned ch) const { return wave_n_[ch]; }  // CHxN pin

    // DMA requests (RM0091 18.4.4 UDE, CCxDE): an update event with UDE, a CCx match with
    // CCxDE (or the update event, with CCDS) raises line `line` (tim::DmaLine); it stays
    // up until the DMA controller acknowledges it, as the bus handshake does.
    bool dma_request(unsigned line) const;
    void dma_acknowledge(unsigned line);

    // ---- Inputs (RM0091 17.3.4-17.3.7, 18.3.5-18.3.7, 18.3.14-18.3.16) ----
    // The level at the pin routed to TIMx_CH(ch+1) (ch 0-based), to TIMx_ETR and to TIMx_BKIN,
    // from time t on. Unchanged levels are ignored.
    void channel_input(unsigned ch, bool level, Time t);
    void etr_input(bool level, Time t);
    void break_input(bool level, Time t);
    // TIM14_OR (19.4.11): the frequency of the clock TI1_RMP selects (RTC clock, HSE/32, MCO),
    // 0 for one that is not running; asked when TI1 is remapped or the clocks change.
    std::function<uint64_t(tim::Ti1Remap, Time)> remap_source_hz;
    // The clock TI1 is remapped to may have started, stopped or changed (an RCC access):
    // asks remap_source_hz again. Nothing happens while TI1 is the pin.
    void remap_source_changed(Time now);

    // ---- Master and slave (17.3.15, 18.3.15, 18.3.19) ----
    // ITRn (0..3) of this timer is `master`'s TRGO (the ITR tables of RM0091: 17.4.3, 18.4.3, 20.4.3).
    void connect_itr(unsigned n, Stm32f0Tim &master);
    bool trgo() const { return trgo_; }  // TRGO's level (pulses are instantaneous)
    // Called at each TRGO pulse (MMS reset, update, compare pulse) and each rising edge of a
    // level TRGO (enable, OCxREF), with its time. The model settles TRGO in time (wakes up for
    // it) only while something listens: a slave timer using it, or trgo_listened() returning true.
    // Without a listener the call still comes, when the model next settles (late).
    std::function<void(Time)> on_trgo;
    std::function<bool()> trgo_listened;
    // Called at each capture (input channel) or compare match (output channel) event of ch
    // (0-based), with its time; in time only while cc_event_listened(ch) returns true.
    std::function<void(Time, unsigned ch)> on_cc_event;
    std::function<bool(unsigned ch)> cc_event_listened;
    // A listener started or stopped listening (trgo_listened or cc_event_listened now answers
    // otherwise): the timer settles at now and plans its wake-ups again.
    void listeners_changed(Time now);

    uint32_t peek(uint32_t offset, Time now) override;

    // Bench observers (pins and bus as a logic analyser sees them).
    std::function<void(Time, unsigned ch, PwmWave)> on_wave;                // a channel's waveform changed
    std::function<void(Time, unsigned ch, PwmWave)> on_complementary_wave;  // a CHxN waveform changed
    std::function<void(Time, unsigned ch)> on_compare_write;                // software wrote CCRx
    std::function<void(Time)> on_compare_load;                              // an update event loaded written CCRx

private:
    // rise_s here: ticks from the counter period's start (CNT = 0 counting up, ARR counting
    // down) to the rising edge; publish() makes it a time.
    struct Outputs {
        PwmWave main, complementary;
    };
    double period_position(Time t) const;  // ticks (fractional) since the counter period began
    uint64_t cycles_at(Time t) const;
    Time time_of(uint64_t cycle) const;
    uint64_t ticks_at(Time t) const;
    Time time_at_tick(uint64_t tick) const;
    bool center() const { return tim::CMS.get(cr1_) != tim::kEdgeAligned; }
    bool has_bdtr() const { return shape_.bdtr != 0; }
    uint64_t segment_ticks() const;
    uint32_t value_at(uint64_t tick) const;
    uint64_t match_tick(unsigned ch, uint64_t segment) const;
    uint32_t counter(Time now) const;
    // A new count from `now` at the current kernel clock, the prescaler having already
    // counted `prescaler_count` periods of its step (0: the step starts now).
    void rebase(Time now, uint32_t cnt, bool down, uint64_t prescaler_count = 0);
    uint64_t prescaler_count(Time now) const;
    void restart_segment(uint64_t cycle, uint32_t cnt, bool down);
    void restart_here(Time now, uint32_t cnt, bool down);
    void advance(Time now);
    void matches(uint64_t after, uint64_t upto);
    void compare_match(unsigned ch, Time t);
    void boundary(uint64_t segment);
    void load_shadows(Time t);
    void update_requests(bool from_software, Time t);
    void software_update(Time now);
    bool break_active() const;
    Time periodic_time(uint64_t edge) const;
    void generate_events(uint32_t egr, Time now);
    bool reference_level(unsigned ch, Time now) const;
    Outputs outputs(unsigned ch) const;
    double dead_time_s() const;
    void publish(Time t);
    bool output_channel(unsigned ch) const;
    bool preload(unsigned ch) const;
    uint32_t ccmr_field(unsigned ch, Field f) const;
    uint32_t ccmr_writable(unsigned index) const;
    bool match_observable(unsigned ch) const;
    bool update_observable() const;
    uint32_t accept(uint32_t offset, uint32_t value, uint32_t writable, Time now);
    bool present(uint32_t offset) const;
    void report(Time now, uint32_t offset, const std::string &what);      // the firmware's mistake
    void report_gap(Time now, uint32_t offset, const std::string &what);  // what the model lacks
    void report_unmodelled_outputs(Time now, uint32_t offset);
    void on_event(Time t) override;
    void update_irq();
    void schedule();
    // Counting and update events shared by internal and external clocks.
    void advance_counter(Time now);
    bool overflow_update(Time t);
    uint64_t count_hz() const;
    bool externally_clocked() const;
    void external_tick(Time t, bool down);
    void recount(Time now);
    // Inputs, captures, the slave-mode controller, TRGO (stm32f0_tim_input.cpp).
    bool input_mode(unsigned ch) const { return ch < shape_.channels && ccmr_field(ch, tim::CCS) != tim::kCcOutput; }
    unsigned capture_source(unsigned ch) const;  // the TI (0-based) channel ch captures, or 4 for TRC
    Time filter_delay(unsigned ti) const;
    Time filter_time(uint32_t setting) const;
    void etr_edge(bool level, Time t);
    void raw_input(unsigned ti, bool level, Time t);
    void filtered_edge(unsigned ti, bool level, Time t);
    void capture_edge(unsigned ch, bool level, Time t);
    void capture(unsigned ch, Time t);
    void cc_event(unsigned ch, Time t);
    bool trigger_level() const;
    void trigger_changed(Time t, bool pulse);
    void slave_trigger(bool level, Time t);
    void encoder_edge(unsigned ti, Time t);
    void itr_changed(const Stm32f0Tim &master, Time t, bool pulse);
    void trgo_pulse(Time t);
    void refresh_trgo(Time t);
    bool trgo_observable() const;
    bool cc_listened(unsigned ch) const { return cc_event_listened && cc_event_listened(ch); }
    void sync_masters(Time now);
    void inputs_due(Time now);
    Time next_input_time(bool observable_only) const;
    bool follows(const Stm32f0Tim &master) const;
    void count_capture(unsigned ch, Time t);
    void restart_periodic(Time now);
    void periodic_captures(Time upto);
    bool capture_observable(unsigned ch) const;
    void input_config_changed(Time now);
    void write_smcr(uint32_t v, Time now);
    uint32_t burst_offset(Time now);

    const tim::Shape shape_;
    IrqFn cc_irq_;
    bool cc_irq_level_ = false;
    uint32_t cr1_ = 0, cr2_ = 0, smcr_ = 0, dier_ = 0, sr_ = 0, ccmr_[2] = {0, 0}, ccer_ = 0;
    uint32_t psc_ = 0, psc_active_ = 0, arr_ = 0, arr_active_ = 0;
    uint32_t rcr_ = 0, repetition_ = 0, bdtr_ = 0, dcr_ = 0, or_ = 0;
    std::array<uint32_t, 4> ccr_{}, ccr_active_{};
    std::array<bool, 4> ref_{};  // OCxREF as the match-driven modes (and frozen) hold it
    bool compare_written_ = false;
    uint32_t dma_pending_ = 0;         // bit per tim::DmaLine
    uint32_t reserved_reported_ = 0;   // bit per register (offset / 4): reserved-bit write already logged
    // Counting: kernel clock `hz_` since `epoch_`, where the cycle count is `epoch_cycle_`
    // (the periods the prescaler had counted in its step when the clock last changed).
    // The current segment (a run in one direction up to the next overflow or underflow)
    // began with the counter at `base_cnt_` at cycle `base_cycle_`; its ticks up to
    // `done_ticks_` are settled.
    Time epoch_ = 0;
    uint64_t epoch_cycle_ = 0;
    uint64_t hz_ = 0;
    uint64_t base_cycle_ = 0;
    uint32_t base_cnt_ = 0;
    bool down_ = false;
    uint64_t done_ticks_ = 0;
    uint32_t stopped_cnt_ = 0;
    std::array<PwmWave, 4> wave_{}, wave_n_{};
    // Inputs: each TIx at the pin and after its filter (a filtered edge becomes due `ti_due_`
    // after the pin's, and is dropped if the pin changes back first: 18.3.5), the ICx
    // prescalers' event counts, TRGI, ETR and its prescaler, the external clock's prescaler.
    std::array<bool, 4> pin_{}, ti_raw_{}, ti_f_{};
    std::array<Time, 4> ti_due_{};
    std::array<uint32_t, 4> ic_events_{};
    bool trgi_ = false, etr_ = false, etr_raw_ = false, bkin_ = false;
    Time etr_due_ = kNever;
    uint32_t etr_events_ = 0, ext_prescale_ = 0;
    // TIM14's TI1 remapped to a clock: a square wave of `periodic_hz_` (edge j at
    // periodic_phase_ + j / (2 hz)); the next edge index that captures, and the step.
    uint64_t periodic_hz_ = 0;
    Time periodic_phase_ = 0, periodic_delay_ = 0;
    uint64_t periodic_next_ = 0, periodic_step_ = 0;
    // Master and slave.
    std::array<Stm32f0Tim *, 4> itr_{};
    std::vector<Stm32f0Tim *> slaves_;
    bool trgo_ = false;
    bool advancing_ = false;
    bool lock_written_ = false;
    uint32_t burst_index_ = 0;  // DMAR accesses of the current DMA burst (17.3.21)
    int burst_line_ = -1;       // the DMA request line whose burst is under way (-1: none)
};

}  // namespace hil
