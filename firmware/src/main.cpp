// SPDX-License-Identifier: MIT
// hilbench flight firmware: boot sequence, 5 ms control period, link command handling.
#include <stdint.h>
#include <string.h>

#include "board.hpp"
#include "clock.hpp"
#include "control.hpp"
#include "cortex_m.hpp"
#include "esc_pwm.hpp"
#include "fault_record.hpp"
#include "i2c_master.hpp"
#include "l3gd20.hpp"
#include "link_protocol.hpp"
#include "lsm303dlhc.hpp"
#include "regs/nvic.hpp"
#include "uart_link.hpp"
#include "watchdog.hpp"

namespace {

constexpr uint16_t kFirmwareVersion = 1;
// Both sensors need a few ms after power-up before they answer reliably (their boot
// procedure); 10 ms of busy delay before the first I2C transfer.
constexpr uint32_t kSensorBootDelay_ms = 10;

I2cMaster g_i2c;
l3gd20::Gyro g_gyro(g_i2c);
lsm303dlhc::Accelerometer g_accel(g_i2c);
control::Controller g_controller;
hlink::Parser g_parser;

// Faults that hold from boot on (sensor identity/configuration).
uint8_t g_persistent_faults = 0;
bool g_hardware_ok = false;
uint32_t g_period_index = 0;
uint32_t g_rejected_commands = 0;

// Counter values at the previous telemetry frame, to flag what happened since.
struct EventCounts {
    uint32_t link_rx_events;
    uint16_t overruns;
};
EventCounts g_reported = {0, 0};

uint32_t link_rx_events() { return g_parser.dropped() + uart_link::rx_errors() + g_rejected_commands; }

void send_boot(uint8_t faults) {
    const uint8_t payload[4] = {hlink::kProtocolVersion, faults, static_cast<uint8_t>(kFirmwareVersion & 0xFFu),
                                static_cast<uint8_t>(kFirmwareVersion >> 8)};
    uint8_t frame[sizeof payload + hlink::kOverhead];
    const unsigned n = hlink::encode(hlink::MsgType::Boot, payload, sizeof payload, frame);
    uart_link::send_frame(frame, n);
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
        return frame.len == 4 && g_controller.set_reference(payload_f32(frame.payload)) == CommandError::None;
    case hlink::MsgType::SetMode:
        return frame.len == 2 && g_controller.set_mode(frame.payload[0], frame.payload[1]) == CommandError::None;
    case hlink::MsgType::Arm:
        return frame.len == 1 && g_controller.set_arm(frame.payload[0]) == CommandError::None;
    case hlink::MsgType::SetParam:
        return frame.len == 5 &&
               g_controller.set_param(frame.payload[0], payload_f32(frame.payload + 1)) == CommandError::None;
    case hlink::MsgType::Boot:
    case hlink::MsgType::Telemetry: break;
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

void run_period() {
    esc_pwm::begin_period();

    control::Sample sample{};
    l3gd20::Rates rates{};
    lsm303dlhc::Acceleration accel{};
    // The accelerometer is not read once the gyro has failed: the period is lost anyway.
    sample.valid = g_gyro.read_rates(rates) == I2cError::None && g_accel.read_acceleration(accel) == I2cError::None;
    sample.gyro_x_rad_s = rates.x_rad_s;
    sample.accel_x = accel.x_g;
    sample.accel_y = accel.y_g;
    sample.accel_z = accel.z_g;

    const control::Output out = g_controller.step(sample, g_hardware_ok);
    esc_pwm::write_pulses(out.pulse_us);

    uint8_t faults = g_persistent_faults;
    if (!sample.valid) faults |= hlink::FaultI2C;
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
    t.faults = faults;
    t.overruns = overruns;
    t.disturbance = out.disturbance;
    uint8_t frame[sizeof t + hlink::kOverhead];
    const unsigned n = hlink::encode(hlink::MsgType::Telemetry, &t, sizeof t, frame);
    uart_link::send_frame(frame, n);

    esc_pwm::end_period();
}

// Clock failure: motors never driven (PWM pins stay unconfigured inputs), the Boot
// frame has been queued; only interrupts (link TX) run from here on.
[[noreturn]] void safe_idle() {
    for (;;) cortex::wait_for_interrupt();
}

uint8_t init_sensors() {
    uint8_t faults = 0;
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

int main() {
    uint8_t boot_faults = fault_record::take_unreported() ? hlink::FaultCrashReset : 0;

    const clock::ClockResult clk = clock::configure_sysclk_48mhz();
    clock::enable_peripheral_clocks();
    board::configure_link_pins();
    uart_link::init(clk.sysclk_hz, board::kLinkBaud);  // BRR follows the clock actually running
    nvic::enable_irq(board::irq::kUsart1);
    nvic::enable_irq(board::irq::kDma1Ch2_3);
    if (clk.error != clock::ClockError::None) {
        cortex::irq_enable();
        send_boot(boot_faults | hlink::FaultClock);
        safe_idle();
    }

    board::configure_sensor_and_esc_pins();
    esc_pwm::init();  // ESCs see the safe 1000 us pulse from here on
    nvic::enable_irq(board::irq::kTim3);
    cortex::irq_enable();

    g_i2c.init();
    cortex::delay_cycles(clk.sysclk_hz / 1000u * kSensorBootDelay_ms);
    const uint8_t sensor_faults = init_sensors();
    g_persistent_faults = sensor_faults & (hlink::FaultGyroId | hlink::FaultAccelId);
    g_hardware_ok = g_persistent_faults == 0;
    send_boot(boot_faults | sensor_faults);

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
        if (esc_pwm::period_due()) {
            run_period();
            watchdog::refresh();
        }
    }
}
