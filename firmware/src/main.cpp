// SPDX-License-Identifier: MIT
// hilbench flight firmware: boot sequence, 5 ms control period, link command handling.
#include <stdint.h>
#include <string.h>

#include "board.hpp"
#include "bounded_wait.hpp"
#include "clock.hpp"
#include "control.hpp"
#include "cortex_m.hpp"
#include "esc_dshot.hpp"
#include "esc_pwm.hpp"
#include "fault_record.hpp"
#include "flash_page.hpp"
#include "i2c_master.hpp"
#include "image_check.hpp"
#include "l3gd20.hpp"
#include "link_protocol.hpp"
#include "lsm303dlhc.hpp"
#include "param_store.hpp"
#include "rc_input.hpp"
#include "regs/nvic.hpp"
#include "regs/rcc.hpp"
#include "regs/systick.hpp"
#include "spi_master.hpp"
#include "stack_watermark.hpp"
#include "uart_link.hpp"
#include "watchdog.hpp"

namespace {

constexpr uint16_t kFirmwareVersion = 2;  // 2: protocol 3, parameter store
// Both sensors need a few ms after power-up before they answer reliably (their boot
// procedure, 5 ms in both datasheets); the image check runs meanwhile, and the first
// I2C transfer waits until this much time, timed on SysTick, has passed. The busy loop
// this replaced was meant as 10 ms but took 26.88 ms at the bench's CPU timing (7
// instructions an iteration where it counted 4 cycles): the sensors are configured when
// they were before, so no case's timing moved.
constexpr uint32_t kSensorBootDelay_us = 26880;
// After a fault reset that follows another (a fault that outlasts the reboot, such as a
// bus error on the sensor bus), the ESCs stay at the safe pulse this many PWM frames (2.5 ms each)
// before the sensors are touched again, doubled for each further one in the row up to
// kCrashHoldMaxShift doublings (10 ms, 20 ms, ... 1.28 s): a lasting fault costs a few
// resets, not one every 3 ms.
constexpr uint32_t kCrashHoldFrames = 4;
constexpr uint32_t kCrashHoldMaxShift = 7;
// Both sensor reads together take about 0.45 ms at 400 kHz; past this point of the
// period the read is abandoned and the period runs with the motors safe.
constexpr uint32_t kSensorDeadline_us = 2000;
// Wakes while waiting for one transfer: its own 3 interrupts, link RX bytes (23 per ms
// at most), the ESC timer's update. A bound beyond which the wait ends regardless.
constexpr unsigned kMaxWakesPerTransfer = 128;

I2cMaster g_i2c;  // the sensor bus: the accelerometer, and the gyro unless the board puts it on SPI
l3gd20::Gyro g_gyro(g_i2c);
lsm303dlhc::Accelerometer g_accel(g_i2c);
control::Controller g_controller;
hlink::Parser g_parser;

// Faults that hold until their cause goes (sensor identity, unusable parameter page, failed save).
uint16_t g_persistent_faults = 0;
uint32_t g_param_sequence = 0;  // save counter of the page in force
bool g_hardware_ok = false;
bool g_image_ok = false;  // the image matched its trailer at boot; Arm is refused otherwise
// In-flight sensor checks (verify_sensor), one sensor per period: a wrong read-back holds
// the motors safe from the next period until a check reads right again.
bool g_gyro_verified = true;
bool g_accel_verified = true;
bool g_check_gyro_next = true;
uint32_t g_period_index = 0;
uint32_t g_rejected_commands = 0;

// Counter values at the previous telemetry frame, to flag what happened since.
struct EventCounts {
    uint32_t link_rx_events;
    uint16_t overruns;
};
EventCounts g_reported = {0, 0};

uint32_t link_rx_events() { return g_parser.dropped() + uart_link::rx_errors() + g_rejected_commands; }

template <typename Payload>
void send(hlink::MsgType type, const Payload &payload) {
    uint8_t frame[sizeof payload + hlink::kOverhead];
    const unsigned n = hlink::encode(type, &payload, sizeof payload, frame);
    uart_link::send_frame(frame, n);
}

// RCC_CSR's reset flags, read once and cleared so the next boot sees only its own cause.
uint8_t take_reset_flags() {
    auto &csr = rcc::regs().csr;
    const uint8_t flags = static_cast<uint8_t>(rcc::Csr::RESET_FLAGS::get(csr.read()));
    csr.set(rcc::Csr::RMVF);
    return flags;
}

void send_boot(uint8_t reset_flags, uint16_t faults, hlink::ParamSource source) {
    hlink::Boot b{};
    b.protocol = hlink::kProtocolVersion;
    b.reset_flags = reset_flags;
    b.firmware_version = kFirmwareVersion;
    b.faults = faults;
    b.param_source = static_cast<uint8_t>(source);
    send(hlink::MsgType::Boot, b);
}

void send_fault_report() {
    const fault_record::Record &r = fault_record::g_record;
    const hlink::FaultReport report{r.count, r.exception, r.pc, r.lr, r.xpsr};
    send(hlink::MsgType::FaultReport, report);
}

// The stored parameters, if the page is usable; defaults otherwise.
hlink::ParamSource load_params() {
    float values[hlink::kParamCount];
    uint32_t sequence = 0;
    hlink::ParamSource source =
        param_store::decode(flash_page::read(flash_page::kParamPage), flash_page::kPageBytes, values, sequence);
    if (source == hlink::ParamSource::Stored && !g_controller.set_all(values)) source = hlink::ParamSource::Invalid;
    if (source == hlink::ParamSource::Stored) g_param_sequence = sequence;
    if (source != hlink::ParamSource::Stored && source != hlink::ParamSource::Erased)
        g_persistent_faults |= hlink::FaultParamsDefault;
    return source;
}

// SaveParams: only while disarmed (the erase holds the CPU in this loop ~40 ms).
hlink::SaveResult save_params() {
    if (g_controller.armed()) return hlink::SaveResult::RefusedArmed;
    float values[hlink::kParamCount];
    g_controller.get_all(values);
    uint8_t image[param_store::kImageBytes];
    param_store::encode(values, g_param_sequence + 1u, image);
    watchdog::refresh();
    const flash_page::Result r = flash_page::write(flash_page::kParamPage, image, sizeof image);
    watchdog::refresh();
    switch (r) {
    case flash_page::Result::Ok:
        ++g_param_sequence;
        g_persistent_faults &= static_cast<uint16_t>(~(hlink::FaultParamsDefault | hlink::FaultParamsSave));
        return hlink::SaveResult::Saved;
    case flash_page::Result::EraseFailed: g_persistent_faults |= hlink::FaultParamsSave; return hlink::SaveResult::EraseFailed;
    case flash_page::Result::ProgramFailed: g_persistent_faults |= hlink::FaultParamsSave; return hlink::SaveResult::ProgramFailed;
    case flash_page::Result::VerifyFailed: break;
    }
    g_persistent_faults |= hlink::FaultParamsSave;
    return hlink::SaveResult::VerifyFailed;
}

float payload_f32(const uint8_t *bytes) {
    float value;
    memcpy(&value, bytes, sizeof value);  // little-endian IEEE 754, as the core
    return value;
}

// Applies one host command; false if it was malformed or refused (state unchanged).
bool handle_command(const hlink::Frame &frame) {
    using control::CommandError;
    switch (frame.type) {
    case hlink::MsgType::SetReference:
        // With an RC receiver (board file rc_input) the reference is the receiver's; the link's only keeps the link alive.
        if constexpr (board::kRcSbus) return frame.len == 4;
        return frame.len == 4 && g_controller.set_reference(payload_f32(frame.payload)) == CommandError::None;
    case hlink::MsgType::SetMode:
        return frame.len == 2 && g_controller.set_mode(frame.payload[0], frame.payload[1]) == CommandError::None;
    case hlink::MsgType::Arm:
        if (frame.len == 1 && frame.payload[0] == 1 && !g_image_ok) return false;  // a corrupt image never flies
        return frame.len == 1 && g_controller.set_arm(frame.payload[0]) == CommandError::None;
    case hlink::MsgType::SetParam:
        return frame.len == 5 &&
               g_controller.set_param(frame.payload[0], payload_f32(frame.payload + 1)) == CommandError::None;
    case hlink::MsgType::GetParam: {
        if (frame.len != 1) return false;
        // The packed message's float is unaligned: a Cortex-M0 store to it would fault.
        float value = 0.0f;
        const bool known = g_controller.get_param(frame.payload[0], value);
        const hlink::ParamValue v{frame.payload[0], static_cast<uint8_t>(known ? 1 : 0), value};
        send(hlink::MsgType::ParamValue, v);
        return v.known == 1;
    }
    case hlink::MsgType::SaveParams: {
        if (frame.len != 0) return false;
        const hlink::ParamsSaved saved{static_cast<uint8_t>(save_params()), g_param_sequence};
        send(hlink::MsgType::ParamsSaved, saved);
        return saved.result == static_cast<uint8_t>(hlink::SaveResult::Saved);
    }
    case hlink::MsgType::Boot:
    case hlink::MsgType::Telemetry:
    case hlink::MsgType::ParamValue:
    case hlink::MsgType::ParamsSaved:
    case hlink::MsgType::FaultReport: break;
    }
    return false;
}

void drain_link() {
    hlink::Frame frame;
    uint8_t byte;
    // At most one ring's worth per call, so a flooded link cannot starve the period.
    for (unsigned i = 0; i < uart_link::kRxRingBytes && uart_link::receive(byte); ++i) {
        if (!g_parser.feed(byte, frame)) continue;
        g_controller.link_alive();
        if (!handle_command(frame)) ++g_rejected_commands;
    }
}

// One SysTick interrupt `us` from now: it wakes the CPU at a deadline nothing else marks.
void wake_in(uint32_t us) {
    auto &st = systick::regs();
    st.csr.write(reg::Bits<systick::Csr>());
    st.rvr.write(systick::Rvr::RELOAD::of(us * (board::kSysclkHz / 1'000'000u)));
    st.cvr.write(reg::Bits<systick::Cvr>());
    st.csr.write(systick::Csr::ENABLE | systick::Csr::TICKINT | systick::Csr::CLKSOURCE);
}

// SysTick as a stopwatch (no interrupt): started for `us`, then waited out. At most
// 2^24 cycles (349 ms at 48 MHz).
void stopwatch_start(uint32_t us) {
    auto &st = systick::regs();
    st.csr.write(reg::Bits<systick::Csr>());
    st.rvr.write(systick::Rvr::RELOAD::of(us * (board::kSysclkHz / 1'000'000u) - 1u));
    st.cvr.write(reg::Bits<systick::Cvr>());
    st.csr.write(systick::Csr::ENABLE | systick::Csr::CLKSOURCE);
}

void stopwatch_wait(uint32_t us) {
    // Each poll is a load, a test and a branch: more than 4 cycles.
    wait_until([] { return systick::regs().csr.read().any(systick::Csr::COUNTFLAG); },
               us * (board::kSysclkHz / 1'000'000u) / 4u + 1u);
    systick::regs().csr.write(reg::Bits<systick::Csr>());
}

// After a fault reset in a row with others: the ESCs at the safe pulse (the ESC timer runs),
// the core asleep between PWM frames, for kCrashHoldFrames << (streak - 2) frames.
void hold_after_repeated_crash(uint32_t streak) {
    if (streak < 2u) return;
    const uint32_t shift = streak - 2u < kCrashHoldMaxShift ? streak - 2u : kCrashHoldMaxShift;
    const uint32_t frames = kCrashHoldFrames << shift;
    const uint32_t start = esc_pwm::update_count();
    // Each wake is a timer update or a link byte (23 per frame at most).
    for (uint32_t wake = 0; wake < frames * 32u; ++wake) {
        cortex::irq_disable();
        const bool done = esc_pwm::update_count() - start >= frames;
        if (!done) cortex::wait_for_interrupt();
        cortex::irq_enable();
        if (done) break;
    }
}

// Sleeps until the running I2C transfer ends, or the period's sensor deadline passes.
I2cError await_transfer() {
    I2cError result = I2cError::Timeout;
    const uint32_t elapsed = esc_pwm::period_elapsed_us();
    wake_in(elapsed < kSensorDeadline_us ? kSensorDeadline_us - elapsed : 1u);
    for (unsigned wake = 0; wake < kMaxWakesPerTransfer; ++wake) {
        // PRIMASK set: an interrupt between the check and WFI still wakes it.
        cortex::irq_disable();
        const bool done = g_i2c.read_done(result);
        const bool late = esc_pwm::period_elapsed_us() >= kSensorDeadline_us;
        if (!done && !late) cortex::wait_for_interrupt();
        cortex::irq_enable();
        if (done || late) break;
    }
    systick::regs().csr.write(reg::Bits<systick::Csr>());  // the deadline is no longer needed
    if (g_i2c.read_done(result)) return result;
    g_i2c.abort();
    return I2cError::Timeout;
}

// The gyro, then the accelerometer (not read once the gyro has failed: the period's
// motors are safe anyway). On I2C the core sleeps while interrupts and DMA move the bytes;
// a gyro on SPI is read by polling.
bool read_sensors(l3gd20::Rates &rates, lsm303dlhc::Acceleration &accel) {
    if constexpr (board::kGyroOnSpi) {
        if (!g_gyro.read_rates()) return false;
    } else {
        if (!g_gyro.start_read_rates() || await_transfer() != I2cError::None) return false;
    }
    rates = g_gyro.decode_rates();
    if (!g_accel.start_read_acceleration() || await_transfer() != I2cError::None) return false;
    accel = g_accel.decode_acceleration();
    return true;
}

// One sensor per period, after the period's actuation (so it never delays it): the
// gyro's WHO_AM_I or the accelerometer's CTRL_REG1_A, read back. Bytes a sensor sends
// that are altered on the way (a disturbed bus) pass every transfer check, and a rate
// read with them steers the motors; a known value read wrong gives them away. A transfer
// that fails here leaves the verdict as it was: the next data read meets the same bus.
void verify_sensor() {
    const bool gyro = g_check_gyro_next;
    g_check_gyro_next = !gyro;
    if constexpr (board::kGyroOnSpi) {
        if (gyro) {  // polled: done when it returns
            if (g_gyro.read_identity()) g_gyro_verified = g_gyro.identity_read_back();
            return;
        }
    }
    const bool started = gyro ? g_gyro.start_read_identity() : g_accel.start_read_config();
    if (!started || await_transfer() != I2cError::None) return;
    if (gyro) g_gyro_verified = g_gyro.identity_read_back();
    else g_accel_verified = g_accel.config_read_back();
}

void run_period() {
    esc_pwm::begin_period();

    control::Sample sample{};
    l3gd20::Rates rates{};
    lsm303dlhc::Acceleration accel{};
    const bool read_ok = read_sensors(rates, accel);
    const bool verified = g_gyro_verified && g_accel_verified;
    sample.valid = read_ok && verified;
    sample.gyro_x_rad_s = rates.x_rad_s;
    sample.accel_x = accel.x_g;
    sample.accel_y = accel.y_g;
    sample.accel_z = accel.z_g;

    const control::Output out = g_controller.step(sample, g_hardware_ok);
    if constexpr (board::kEscDshot) {  // disarmed: DShot 0; armed: the pulse's throttle
        uint16_t value[esc_dshot::kChannels];
        const control::Params &p = g_controller.params();
        for (unsigned m = 0; m < esc_dshot::kChannels; ++m)
            value[m] = esc_dshot::value_from_pulse(out.pulse_us[m], g_controller.armed(), p.esc_min_us, p.esc_max_us);
        esc_dshot::write(value);
    } else {
        esc_pwm::write_pulses(out.pulse_us);
    }

    if (clock::crystal_lost()) g_persistent_faults |= hlink::FaultHse;  // the clock security system fired
    uint16_t faults = g_persistent_faults;
    if (!read_ok) faults |= hlink::FaultI2C;
    if (!verified) faults |= hlink::FaultSensorCheck;
    if (out.sensor_fault) faults |= hlink::FaultSensorValue;
    if (out.link_silent) faults |= hlink::FaultLinkSilent;
    const uint16_t overruns = esc_pwm::overrun_count();
    if (overruns != g_reported.overruns) faults |= hlink::FaultOverrun;
    const uint32_t rx_events = link_rx_events();
    if (rx_events != g_reported.link_rx_events) faults |= hlink::FaultLinkRx;
    g_reported = {rx_events, overruns};

    hlink::Telemetry t;
    t.loop_count = g_period_index++;
    t.reference_rad = g_controller.reference_rad();
    t.angle_rad = out.angle_rad;
    t.rate_rad_s = out.rate_rad_s;
    t.command = out.command;
    t.mode = static_cast<uint8_t>(g_controller.mode());
    t.status = static_cast<uint8_t>((g_controller.armed() ? hlink::StatusArmed : 0) |
                                    (g_controller.observer_on() ? hlink::StatusObserver : 0) |
                                    (g_controller.bias_done() ? hlink::StatusBiasDone : 0) |
                                    (g_controller.esc_ready() ? hlink::StatusEscReady : 0) |
                                    (out.motors_driven ? hlink::StatusDriven : 0));
    t.faults = faults;
    t.overruns = overruns;
    t.disturbance = out.disturbance;
    const uint32_t free_stack = stack_watermark::free_bytes();
    t.stack_free = static_cast<uint16_t>(free_stack > UINT16_MAX ? UINT16_MAX : free_stack);
    const uint32_t work = esc_pwm::period_elapsed_us();
    t.work_us = static_cast<uint16_t>(work > UINT16_MAX ? UINT16_MAX : work);
    send(hlink::MsgType::Telemetry, t);

    if (g_hardware_ok) verify_sensor();
    if constexpr (board::kLedCount > 0) board::set_led(0, g_controller.armed());  // LED 1: armed
    if (t.loop_count + 1u == fault_record::kSteadyPeriods) fault_record::clear_streak();
    esc_pwm::end_period();
}

// Clock failure: motors never driven (PWM pins stay unconfigured inputs), the Boot
// frame has been queued; only interrupts (link TX) run from here on.
[[noreturn]] void safe_idle() {
    for (;;) cortex::wait_for_interrupt();
}

uint16_t init_sensors() {
    uint16_t faults = 0;
    switch (g_gyro.init()) {
    case l3gd20::InitStatus::Ok: break;
    case l3gd20::InitStatus::BusError: faults |= hlink::FaultGyroId | hlink::FaultI2C; break;
    case l3gd20::InitStatus::WrongIdentity:
    case l3gd20::InitStatus::ConfigMismatch: faults |= hlink::FaultGyroId; break;
    }
    switch (g_accel.init()) {
    case lsm303dlhc::InitStatus::Ok: break;
    case lsm303dlhc::InitStatus::BusError: faults |= hlink::FaultAccelId | hlink::FaultI2C; break;
    case lsm303dlhc::InitStatus::WrongIdentity:
    case lsm303dlhc::InitStatus::ConfigMismatch: faults |= hlink::FaultAccelId; break;
    }
    return faults;
}

}  // namespace

extern "C" void SensorI2c_IRQHandler() { g_i2c.on_irq(); }
// The sensor deadline: one shot, its only job is to wake the CPU.
extern "C" void SysTick_Handler() { systick::regs().csr.write(reg::Bits<systick::Csr>()); }

int main() {
    const bool crashed = fault_record::take_unreported();
    const uint16_t boot_faults = crashed ? hlink::FaultCrashReset : 0;
    const uint8_t reset_flags = take_reset_flags();
    const hlink::ParamSource param_source = load_params();

    const clock::ClockResult clk = clock::configure_sysclk_48mhz();
    clock::enable_peripheral_clocks();
    board::configure_link_pins();
    uart_link::init(clk.sysclk_hz, board::kLinkBaud);  // BRR follows the clock actually running
    nvic::enable_irq(board::irq::kLink);
    nvic::enable_irq(board::irq::kLinkTxDma);
    if (clk.error != clock::ClockError::None) {
        cortex::irq_enable();
        send_boot(reset_flags, boot_faults | g_persistent_faults | hlink::FaultClock, param_source);
        if (crashed) send_fault_report();
        safe_idle();
    }

    if (clk.hse_failed) g_persistent_faults |= hlink::FaultHse;  // reported in Boot and every Telemetry frame
    board::configure_sensor_and_esc_pins();
    if constexpr (board::kRcSbus) {
        board::configure_rc_pin();
        rc_input::init(clk.sysclk_hz);
        nvic::enable_irq(board::irq::kRcInput);
    }
    esc_pwm::init(control::pulse_from_command(g_controller.params(), 0.0f));  // ESCs see the safe pulse from here on
    nvic::enable_irq(board::irq::kPeriodTimer);
    nvic::enable_irq(board::irq::kSensorI2c);
    cortex::irq_enable();

    hold_after_repeated_crash(fault_record::streak());
    g_i2c.init();
    if constexpr (board::kGyroOnSpi) spi_master::init();
    stopwatch_start(kSensorBootDelay_us);
    g_image_ok = image_check::check() == image_check::Result::Ok;
    stopwatch_wait(kSensorBootDelay_us);
    if (!g_image_ok) g_persistent_faults |= hlink::FaultImage;
    const uint16_t sensor_faults = init_sensors();
    g_persistent_faults |= sensor_faults & (hlink::FaultGyroId | hlink::FaultAccelId);
    g_hardware_ok = g_image_ok && (sensor_faults & (hlink::FaultGyroId | hlink::FaultAccelId)) == 0;
    send_boot(reset_flags, boot_faults | g_persistent_faults | sensor_faults, param_source);
    if (crashed) send_fault_report();

    esc_pwm::start_periods();
    // From here a period that never finishes resets the MCU (the IWDG cannot be stopped).
    if (!watchdog::start()) g_persistent_faults |= hlink::FaultClock;
    for (;;) {
        // Sleep only if nothing is pending; with PRIMASK set, WFI still wakes on a
        // pending IRQ, so a flag raised between the check and WFI is not missed.
        cortex::irq_disable();
        if (!esc_pwm::period_due() && !uart_link::rx_pending()) cortex::wait_for_interrupt();
        cortex::irq_enable();

        drain_link();
        if constexpr (board::kRcSbus) {
            float reference_rad;
            if (rc_input::take_reference(reference_rad)) g_controller.set_reference(reference_rad);  // out of range: the last kept
        }
        if (esc_pwm::period_due()) {
            run_period();
            watchdog::refresh();
        }
    }
}
