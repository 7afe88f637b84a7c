// SPDX-License-Identifier: MIT
// The bench inside the emulator: the STM32F072 models, the sensor chips on the board's
// buses, the plant at the pins, the link partner on the board's USART and the recorder, all
// in lockstep with QEMU's virtual clock. The session composes the parts (runtime/) and
// serves the bridge's calls: bus accesses, timer callbacks, resets.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <pthread.h>
#include <string>

#include "hil/bridge_abi.h"
#include "hil/run_config.hpp"
#include "hil/stm32f072.hpp"
#include "runtime/board_sensors.hpp"
#include "runtime/board_wiring.hpp"
#include "runtime/fault_injector.hpp"
#include "runtime/finding_report.hpp"
#include "runtime/firmware_reports.hpp"
#include "runtime/input_driver.hpp"
#include "runtime/link_partner.hpp"
#include "runtime/pin_observer.hpp"
#include "runtime/plant_stepper.hpp"
#include "runtime/recorder.hpp"

namespace hil {

class Session : public EventSink, private FaultActions {
public:
    Session(const hil_host &host, const std::string &config_path);
    ~Session() override;
    int read(uint32_t addr, unsigned size, Time now, uint32_t &value);
    int write(uint32_t addr, unsigned size, uint32_t value, Time now);
    // The fast-forward of polling loops (bridge_abi.h: peek_stable, reads_skipped).
    int peek_stable(uint32_t addr, unsigned size, uint32_t pc, Time now, uint32_t &value, Time &until);
    void reads_skipped(uint32_t addr, unsigned size, uint32_t pc, uint64_t count, Time now);
    void on_timer(Time now);
    void on_reset(Time now);
    // The core goes to sleep (HIL_SLEEP_* bits): Stop or Standby with SLEEPDEEP.
    void on_sleep(Time now, unsigned how);

    void event(Time t, const char *kind, const std::string &text) override { recorder_.event(t, kind, text); }
    void guest_error(Time t, uint32_t addr, const std::string &what) override;
    void unmodelled(Time t, uint32_t addr, const std::string &what, GapScope scope) override;
    bool recording() const override { return recorder_.recording(); }
    const RunConfig &config() const { return cfg_; }

private:
    // A report of either kind; device names the block for a chip outside the MCU (addr is then its register).
    void report(Finding kind, Time t, uint32_t addr, const std::string &what, GapScope scope, const char *device = nullptr);
    bool from_debugger();
    void after_activity();
    bool bus_error_injected(uint32_t addr, Time now);
    void drive_irq(unsigned line, Time t);
    void finish(Time now, const char *why);
    Stm32f072::Host chip_host();
    void wire_board();

    // The faults' one-shot effects (FaultActions).
    void stop_crystal(Time t) override;
    void reset_mcu(Stm32f0Rcc::ResetCause cause, bool sram_lost) override;
    void flip_flash_bits(uint32_t offset, uint8_t bits) override;
    void lose_sram();
    void refresh_irq(unsigned line, Time t) override { drive_irq(line, t); }

    hil_host host_;
    RunConfig cfg_;
    Recorder recorder_;
    FindingReport findings_;
    Scheduler sched_;
    I2cBus i2c1_bus_;
    PlantStepper plant_;
    FaultInjector faults_;
    BoardSensors sensors_;
    FirmwareReports firmware_;
    std::unique_ptr<Stm32f072> chip_;
    std::optional<BoardWiring> wiring_;
    std::optional<PinObserver> pins_;  // only while the event log is kept
    std::optional<LinkPartner> link_;
    std::optional<InputDriver> inputs_;  // only for a case with inputs (its scheduler slots come last)
    Scheduler::Id end_event_ = 0, irq_refresh_event_ = 0;

    Time access_t_ = 0;  // virtual time of the bridge call being served (access, timer, reset)
    std::array<bool, HIL_BRIDGE_NUM_IRQS> irq_level_{};  // what the chip models drive
    std::array<bool, HIL_BRIDGE_NUM_IRQS> irq_seen_{};   // what the NVIC was last given
    uint64_t accesses_ = 0, resets_ = 0, timer_calls_ = 0, watchdog_resets_ = 0;
    uint64_t writes_ = 0;      // of accesses_ (bus_accesses), the writes
    uint64_t sleeps_ = 0;      // WFIs and sleep-on-exits that halted the core (on_sleep)
    uint64_t irq_raises_ = 0;  // peripheral IRQ lines gone high (each one wakes or preempts the core if enabled)
    BusAccess access_;         // the bus access being served
    // Accesses an attached debugger made (the gdbstub, the monitor): neither counted nor
    // reported, and its reads do not change the models (Stm32f072::peek).
    uint64_t debugger_accesses_ = 0;
    bool debugger_access_ = false;
    bool vcpu_known_ = false;
    pthread_t vcpu_thread_{};
    bool powered_ = false, finished_ = false;
    // Why the next QEMU reset happens: SYSRESETREQ (software) unless a model asked for it.
    Stm32f0Rcc::ResetCause pending_reset_ = Stm32f0Rcc::ResetCause::Software;
};

}  // namespace hil
