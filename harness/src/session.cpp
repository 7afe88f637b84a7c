// SPDX-License-Identifier: MIT
// The in-emulator bench (session.hpp): routes the bridge's bus accesses to the chip models,
// runs scheduled events in virtual-time order, drives the NVIC's lines, serves resets and
// writes the run's status when it ends.
#include "session.hpp"

#include <dlfcn.h>
#include <link.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hil/stm32f0_flash.hpp"
#include "runtime/run_status.hpp"
#include "runtime/virtual_time.hpp"
#include "signals.hpp"

namespace hil {

namespace {
constexpr uint32_t kSramBase = 0x20000000u, kSramBytes = 16 * 1024;  // RM0091 2.2.2; STM32F072RB: 16 KiB
constexpr uint32_t kGpioBase = 0x48000000u;                          // GPIOA..F (RM0091 2.2.2)

RunConfig load_run_config(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read run configuration " + path);
    std::stringstream ss;
    ss << in.rdbuf();
    return run_config_from_json(ss.str());
}
}  // namespace

Session::Session(const hil_host &host, const std::string &config_path)
    : host_(host), cfg_(load_run_config(config_path)), recorder_(cfg_),
      findings_(*this, [this] { return host_.guest_pc(host_.ctx); }), plant_(cfg_), faults_(cfg_.faults),
      sensors_(cfg_, [this](Time t) { return plant_.truth_at(t); }, faults_, *this,
               [this](Finding kind, Time t, uint32_t reg, const std::string &what, GapScope scope, const char *chip) {
                   report(kind, t, reg, what, scope, chip);
               }),
      firmware_(*this, [this](Time t) { plant_.advance_to(t); }) {
    faults_.schedule(sched_, *this);  // the faults' events first: ties on the scheduler go to the lowest id
    RccTiming rcc_timing;
    if (cfg_.board.crystal_hz) rcc_timing.hse_hz = cfg_.board.crystal_hz;
    chip_ = std::make_unique<Stm32f072>(*this, sched_, i2c1_bus_, chip_host(), rcc_timing);
    // A board without a crystal: HSEON never brings HSERDY (as if the crystal had failed).
    chip_->rcc.crystal_fails = [this](Time t) {
        if (cfg_.board.crystal_hz == 0) return true;
        Crystal hse;
        faults_.apply("hse", t, hse);
        return !hse.oscillates;
    };
    chip_->rcc.pll_fails = [this](Time t) {
        Pll pll;
        faults_.apply("pll", t, pll);
        return !pll.locks;
    };
    chip_->flash.erase_held_until = [this](Time t) {
        FlashErase erase(t);
        faults_.apply("flash", t, erase);
        return erase.held_until;
    };
    wire_board();

    link_.emplace(cfg_.link_tx, cfg_.link_baud, faults_, *this);
    link_->start(sched_, [this](Time t, uint8_t b, double baud) { wiring_->link_rx(t, b, baud); });
    end_event_ = sched_.add([this](Time t) { finish(t, "duration"); });
    irq_refresh_event_ = sched_.add([this](Time t) {
        for (unsigned line = 0; line < HIL_BRIDGE_NUM_IRQS; ++line) {
            host_.set_irq(host_.ctx, line, 0);
            drive_irq(line, t);
        }
    });
    sched_.at(end_event_, ns_from_seconds(cfg_.duration_s));
    if (!cfg_.inputs.empty()) {
        inputs_.emplace(cfg_.inputs, *chip_, *this);
        inputs_->start(sched_);
    }
}

Stm32f072::Host Session::chip_host() {
    return {
        [this](unsigned line, bool level) {
            irq_level_[line] = level;
            // The time of the model activity that drives it: a scheduled event's own time, else the access.
            drive_irq(line, sched_.running_at() != kNever ? sched_.running_at() : access_t_);
        },
        [this](uint64_t hz) { host_.set_cpu_clock_hz(host_.ctx, hz); },
        [this](Time t, Stm32f0Rcc::ResetCause cause, const char *why) {
            event(t, "reset_request", why);
            pending_reset_ = cause;
            host_.request_reset(host_.ctx);
        },
        [this](uint32_t a, void *buf, unsigned n) { return host_.mem_read(host_.ctx, a, buf, n) == 0; },
        [this](uint32_t a, const void *buf, unsigned n) { return host_.mem_write(host_.ctx, a, buf, n) == 0; },
        [this](uint32_t off, const void *buf, unsigned n) { return host_.flash_store(host_.ctx, off, buf, n) == 0; },
        [this](unsigned line) { return host_.irq_enabled(host_.ctx, line) != 0; },
    };
}

// The sensors, ESCs and USARTs on the chip's pins; the plant's steps with the ESC faults
// (any fault at all: the inputs are set anew every step) and the trace.
void Session::wire_board() {
    wiring_.emplace(cfg_, *chip_, i2c1_bus_, sched_, sensors_, plant_, faults_, *this);
    wiring_->wire_sensors();
    wiring_->wire_escs();
    wiring_->wire_analog();
    if (recorder_.recording()) {
        pins_.emplace(*chip_, *this);
        pins_->wire();
    }
    wiring_->wire_link(
        [this](Time t, uint8_t b) {
            recorder_.link_byte(t, b);
            if (wiring_->console_is_link()) recorder_.console_byte(b);
            firmware_.feed(t, b);
        },
        [this](Time t, uint8_t b) {
            recorder_.console_byte(b);
            recorder_.usart_byte(cfg_.board.console.usart, t, b);
        },
        [this](unsigned usart, Time t, uint8_t b) { recorder_.usart_byte(usart, t, b); });
    if (faults_.any()) plant_.before_step = [this](Time) { wiring_->apply_esc_inputs(); };
    if (recorder_.tracing())
        plant_.after_step = [this](Time t, const RigState &s) {
            std::vector<int> pins;
            for (const NamedPin &p : cfg_.trace_pins)
                pins.push_back(pins_ ? pins_->level(static_cast<unsigned>(p.pin.port), p.pin.pin, t) : -1);
            recorder_.trace_row(t, value_at(cfg_.reference_rad, to_seconds(t), 0.0), s, firmware_.telemetry(), pins);
        };
}

Session::~Session() { finish(plant_.now(), "emulator exit"); }

void Session::guest_error(Time t, uint32_t addr, const std::string &what) {
    report(Finding::guest_error, t, addr, what, GapScope::access);
}

void Session::unmodelled(Time t, uint32_t addr, const std::string &what, GapScope scope) {
    report(Finding::unmodelled, t, addr, what, scope);
}

void Session::report(Finding kind, Time t, uint32_t addr, const std::string &what, GapScope scope, const char *device) {
    if (debugger_access_) return;  // the debugger's, not the firmware's: neither kind
    const Stm32f072::BlockAt at = device ? Stm32f072::BlockAt{device, 0}
                                  : chip_   ? chip_->block_at(addr)
                                            : Stm32f072::BlockAt{"none", addr};
    findings_.report(kind, t, at, addr, what, scope, access_);
}

// The guest's accesses come from QEMU's vCPU thread; an attached debugger's (the gdbstub,
// the monitor's x and xp) from its main loop, where no vCPU is current and guest_pc answers
// 0 (QEMU 7.2's MemTxAttrs carry no debug bit). Once an access with a PC has named the vCPU
// thread, every later access is told apart by its thread alone, without unwinding a PC.
bool Session::from_debugger() {
    const pthread_t self = pthread_self();
    if (vcpu_known_) return !pthread_equal(self, vcpu_thread_);
    if (host_.guest_pc(host_.ctx) == 0) return true;
    vcpu_thread_ = self;
    vcpu_known_ = true;
    return false;
}

void Session::after_activity() {
    const Time next = sched_.next();
    if (next != kNever) host_.call_me_at(host_.ctx, next);
}

bool Session::bus_error_injected(uint32_t addr, Time now) {
    const FaultSpec *f = faults_.block_at(addr, now).accesses_fail;
    if (!f) return false;
    event(now, "bus_error", "fault: access to " + f->target + " answered with a bus error");
    return true;
}

int Session::read(uint32_t addr, unsigned size, Time now, uint32_t &value) {
    if (from_debugger()) {  // what the registers hold, without the effects of a read
        ++debugger_accesses_;
        debugger_access_ = true;
        const bool ok = chip_->peek(addr, size, now, value);
        debugger_access_ = false;
        after_activity();  // a model settled to now may have moved its next event
        return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
    }
    ++accesses_;
    access_t_ = now;
    if (faults_.any() && bus_error_injected(addr, now)) return HIL_BUS_ERROR;
    const BusAccess outer = access_;  // a DMA read of the system-memory window comes back in here
    access_ = {true, false, addr, 0, size};
    const bool ok = chip_->read(addr, size, now, value);
    access_ = outer;
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

// A read the fast-forward would skip: stable by the chip's word (Stm32f072::peek_stable), not
// answered by a fault, and if it reports a finding, one that is by now only counted. Nothing
// it settles may move the next event: the QEMU side has planned up to it.
int Session::peek_stable(uint32_t addr, unsigned size, uint32_t pc, Time now, uint32_t &value, Time &until) {
    until = kNever;
    if (faults_.any() && faults_.block_at(addr, now).accesses_fail) return 0;
    const Time next = sched_.next();
    if (next <= now) return 0;  // an event is due: it runs first (a guest read cannot come before it)
    Stm32f072::ReadReport report;
    debugger_access_ = true;  // the peek reports nothing
    const bool stable = chip_->peek_stable(addr, size, now, value, until, report);
    debugger_access_ = false;
    if (sched_.next() != next) {
        after_activity();
        return 0;
    }
    if (!stable) return 0;
    if (report.any && !findings_.only_counted(report.unmodelled ? Finding::unmodelled : Finding::guest_error,
                                              chip_->block_at(addr), addr, report.scope, pc))
        return 0;
    return 1;
}

void Session::reads_skipped(uint32_t addr, unsigned size, uint32_t pc, uint64_t count, Time now) {
    accesses_ += count;
    uint32_t value = 0;
    Time until = kNever;
    Stm32f072::ReadReport report;
    debugger_access_ = true;
    chip_->peek_stable(addr, size, now, value, until, report);
    debugger_access_ = false;
    if (report.any)
        findings_.count_skipped(report.unmodelled ? Finding::unmodelled : Finding::guest_error, chip_->block_at(addr), addr,
                                report.scope, pc, count);
}

int Session::write(uint32_t addr, unsigned size, uint32_t value, Time now) {
    const bool debugger = from_debugger();  // a debugger's write is the user's: done, not counted
    if (debugger) {
        ++debugger_accesses_;
    } else {
        ++accesses_;
        ++writes_;
    }
    debugger_access_ = debugger;
    access_t_ = now;
    if (!debugger && faults_.any() && bus_error_injected(addr, now)) return HIL_BUS_ERROR;
    // Pin routing changes what the ESCs see: the plant must first reach this moment.
    if (addr >= kGpioBase) plant_.advance_to(now);
    const BusAccess outer = access_;
    access_ = {true, true, addr, value, size};
    const bool ok = chip_->write(addr, size, value, now);
    access_ = outer;
    debugger_access_ = false;
    chip_->service_dma(now);
    after_activity();
    return ok ? HIL_BUS_OK : HIL_BUS_ERROR;
}

void Session::on_timer(Time now) {
    ++timer_calls_;
    access_t_ = now;
    sched_.run_due(now);
    chip_->service_dma(now);
    after_activity();
}

void Session::on_sleep(Time now, unsigned how) {
    if (!(how & HIL_SLEEP_WFE)) ++sleeps_;  // QEMU halts the core for it (a WFE runs on)
    if (!(how & HIL_SLEEP_DEEP)) return;  // Sleep mode: QEMU halts the core, the chip's clocks run on
    access_t_ = now;
    chip_->core_sleep(now, true, (how & HIL_SLEEP_WFE) != 0);
    chip_->service_dma(now);
    after_activity();
}

void Session::on_reset(Time now) {
    access_t_ = now;
    plant_.advance_to(now);  // the reset changes the pins: the plant first reaches this moment
    if (powered_) {
        ++resets_;
        const char *why = pending_reset_ == Stm32f0Rcc::ResetCause::Iwdg  ? "system reset by the independent watchdog"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::Wwdg ? "system reset by the window watchdog"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::Pin ? "system reset by the NRST pin (fault)"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::PowerOn ? "power-on reset after a brown-out (fault)"
                          : pending_reset_ == Stm32f0Rcc::ResetCause::Standby ? "power reset: wake-up from Standby"
                                                                           : "system reset (SYSRESETREQ)";
        if (pending_reset_ == Stm32f0Rcc::ResetCause::Iwdg || pending_reset_ == Stm32f0Rcc::ResetCause::Wwdg) ++watchdog_resets_;
        if (chip_->low_power() == Stm32f072::LowPower::standby) {
            // RM0091 5.3.6: in Standby the 1.8 V domain was off; SRAM content is lost.
            lose_sram();
            event(now, "reset", std::string(why) + " (out of Standby: SRAM lost, PWR_CSR.SBF set)");
        } else {
            event(now, "reset", why);
        }
        chip_->system_reset(now, pending_reset_);
        if (inputs_) inputs_->after_reset(now);
        pending_reset_ = Stm32f0Rcc::ResetCause::Software;
        // QEMU's NVIC forgets its input levels when it resets (after this device): a line
        // still held must pend again once the reset is over.
        sched_.at(irq_refresh_event_, now);
    } else {
        powered_ = true;
        event(now, "reset", "power-on");
        chip_->system_reset(now, Stm32f0Rcc::ResetCause::PowerOn);
        if (inputs_) inputs_->after_reset(now);
        host_.set_cpu_clock_hz(host_.ctx, chip_->rcc.hclk_hz());
    }
    after_activity();
}

void Session::drive_irq(unsigned line, Time t) {
    const bool level = irq_level_[line] || faults_.block_with_irq(line, t).irq_held;
    host_.set_irq(host_.ctx, line, level ? 1 : 0);
    if (level != irq_seen_[line]) {  // for the timing views (hil export): IRQ line changes
        irq_seen_[line] = level;
        irq_raises_ += level;
        if (recording()) event(t, "irq", "line " + std::to_string(line) + (level ? " 1" : " 0"));
    }
}

void Session::stop_crystal(Time t) { chip_->rcc.crystal_stopped(t); }

void Session::reset_mcu(Stm32f0Rcc::ResetCause cause, bool sram_lost) {
    pending_reset_ = cause;
    if (sram_lost) lose_sram();
    host_.request_reset(host_.ctx);
}

// SRAM after its supply was lost (a brown-out, Standby): the bench's fixed pattern, all zeros
// (silicon's content is random; a fixed one keeps runs repeatable).
void Session::lose_sram() {
    const std::vector<uint8_t> zeros(kSramBytes, 0);
    host_.mem_write(host_.ctx, kSramBase, zeros.data(), static_cast<unsigned>(zeros.size()));
}

void Session::flip_flash_bits(uint32_t offset, uint8_t bits) {
    uint8_t b = 0;
    host_.mem_read(host_.ctx, flash::kBase + offset, &b, 1);
    b = static_cast<uint8_t>(b ^ bits);
    host_.flash_store(host_.ctx, offset, &b, 1);
}

namespace {
// The coverage plugin (emulator/plugins/hil_coverage.c), if this QEMU loaded it, stops
// counting at the run's end: the guest runs on until QEMU acts on the shutdown request, for
// as long as the wall clock takes, and that must not reach the case's coverage. Found by its
// exported hil_coverage_stop among the loaded objects (QEMU loads plugins privately).
void stop_coverage_plugin() {
    dl_iterate_phdr(
        [](struct dl_phdr_info *info, size_t, void *) {
            if (!info->dlpi_name || !*info->dlpi_name) return 0;
            void *h = dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD);
            if (!h) return 0;
            void *stop = dlsym(h, "hil_coverage_stop");
            if (stop) reinterpret_cast<void (*)()>(stop)();
            dlclose(h);
            return stop ? 1 : 0;
        },
        nullptr);
}
}  // namespace

void Session::finish(Time now, const char *why) {
    if (finished_) return;
    finished_ = true;
    stop_coverage_plugin();
    plant_.advance_to(now);
    event(now, "end", why);
    RunStatus st;
    st.ended = why;
    st.virtual_ns = now;
    // The sleeps as the core entered them: QEMU's count of its clock warps could miss one
    // that its main loop made first under load (seen once in 230 runs).
    uint64_t warps = 0;
    host_.cpu_stats(host_.ctx, &st.guest_instructions, &warps);
    st.guest_sleeps = sleeps_;
    st.bus_accesses = accesses_;
    st.bus_writes = writes_;
    st.unmodelled_accesses = findings_.total(Finding::unmodelled);
    st.guest_errors = findings_.total(Finding::guest_error);
    st.debugger_accesses = debugger_accesses_;
    st.findings = findings_.json();
    st.resets = resets_;
    st.watchdog_resets = watchdog_resets_;
    st.timer_callbacks = timer_calls_;
    st.irq_raises = irq_raises_;
    st.telemetry_frames = firmware_.telemetry_frames();
    st.boot_frames = firmware_.boot_frames();
    st.link_frames_dropped = firmware_.frames_dropped();
    st.capped = recorder_.capped();
    st.firmware = firmware_.json();
    write_status(cfg_.bundle_dir + "/status.json", st);
    recorder_.close();
    sched_.cancel(end_event_);
    link_->stop(sched_);
    if (inputs_) inputs_->stop(sched_);
    host_.request_shutdown(host_.ctx);
}

}  // namespace hil
