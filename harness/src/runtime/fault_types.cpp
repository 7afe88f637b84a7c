// SPDX-License-Identifier: MIT
// The table of fault types (fault_types.hpp): each effect in a few lines, then the rows.
#include "fault_types.hpp"

#include "hil/stm32f072.hpp"
#include "virtual_time.hpp"
#include "../../../firmware/link/params.hpp"

namespace hil {

namespace {
constexpr int kAxes = 3;
constexpr double kSaturatingRate_rad_s = 40.0;  // 2292 dps: past the L3GD20's widest full scale (2000 dps)
constexpr Time kNoiseDraw_ns = 100'000;         // sensor_noise draws anew every 100 us of virtual time
constexpr uint64_t kNoiseSeedMix = 0xFA17u;     // the noise's draws: a stream of their own from the run's seed
constexpr double kSecondsPerMicrosecond = 1e-6;
constexpr uint8_t kI2cCorruptBits = 0x01;   // i2c_corrupt: bit 0 of every byte the device sends
constexpr uint8_t kLinkCorruptBits = 0x10;  // link_corrupt: bit 4 of every byte the bench sends
// The byte a flash_corrupt fault flips: the parameter page's first stored value.
constexpr uint32_t kParamPageOffset = hlink::kParamPageAddress - flash::kBase;
constexpr uint32_t kCorruptByte = hlink::kParamValuesOffset;
constexpr uint8_t kCorruptBits = 0x01;
// i2c_bus_held: the other master's transfers follow each other by a repeated START this often
// (a 4-byte read at 400 kHz is 1 + 5 x 9 = 46 clocks, 115 us).
constexpr Time kForeignTransfer_ns = 115'000;

// A sensor's input.
void scale_input(const FaultSpec &f, SensedInput &in) {
    for (int a = 0; a < kAxes; ++a) in.axes[a] *= 1.0 + f.value;
}
void offset_input(const FaultSpec &f, SensedInput &in) {
    for (int a = 0; a < kAxes; ++a) in.axes[a] += f.value * in.unit;
}
void drift_input(const FaultSpec &f, SensedInput &in) {
    for (int a = 0; a < kAxes; ++a) in.axes[a] += f.value * in.unit * (to_seconds(in.t) - f.start_s);
}
void add_noise(const FaultSpec &f, SensedInput &in) {
    const uint64_t draw = static_cast<uint64_t>(in.t / kNoiseDraw_ns);
    for (int a = 0; a < kAxes; ++a)
        in.axes[a] += f.value * in.unit * gaussian(in.noise_seed ^ kNoiseSeedMix, static_cast<uint64_t>(a), draw);
}
void saturate_rate(const FaultSpec &, SensedInput &in) {
    if (in.rate) in.axes[0] = kSaturatingRate_rad_s;
}

// A sensor's samples.
void freeze_samples(const FaultSpec &, SampleStream &s) { s.frozen = true; }
void stall_samples(const FaultSpec &, SampleStream &s) { s.stalled = true; }

// A device on its bus, and the bus's lines.
void leave_bus(const FaultSpec &, DeviceAnswers &d) { d.present = false; }
void refuse_data(const FaultSpec &, DeviceAnswers &d) { d.takes_data = false; }
void corrupt_reads(const FaultSpec &, DeviceAnswers &d) { d.read_flips = kI2cCorruptBits; }
void stretch_scl(const FaultSpec &f, DeviceAnswers &d) { d.scl_held_until = ns_from_seconds(f.end_s); }
void hold_sda(const FaultSpec &f, I2cLines &l) { l.sda_held_until = ns_from_seconds(f.end_s); }
void hold_bus(const FaultSpec &f, I2cLines &l) {
    const Time from = ns_from_seconds(f.start_s);
    l.held_until = ns_from_seconds(f.end_s);
    l.foreign_start = l.t < from ? kNever : from + (l.t - from) / kForeignTransfer_ns * kForeignTransfer_ns;
}
void lose_arbitration(const FaultSpec &, I2cLines &l) { l.transfer = I2cBus::LineFault::arbitration_lost; }
void glitch_lines(const FaultSpec &, I2cLines &l) { l.transfer = I2cBus::LineFault::bus_error; }

// An ESC input.
void cut_pulse(const FaultSpec &, EscPulse &p) { p.wave = PwmWave{}; }
void fix_pulse(const FaultSpec &f, EscPulse &p) { p.wave.high_s = f.value * kSecondsPerMicrosecond; }
void weaken_pulse(const FaultSpec &f, EscPulse &p) {  // value: the fraction of the thrust command that gets through
    if (p.wave.high_s > p.min_pulse_s) p.wave.high_s = p.min_pulse_s + f.value * (p.wave.high_s - p.min_pulse_s);
}

// The link's bytes to the firmware.
void drop_byte(const FaultSpec &, LinkByte &b) { b.arrives = false; }
void corrupt_byte(const FaultSpec &, LinkByte &b) { b.value = static_cast<uint8_t>(b.value ^ kLinkCorruptBits); }
void delay_message(const FaultSpec &f, LinkByte &b) { b.delay_ns = ns_from_seconds(f.value); }
void skew_baud(const FaultSpec &f, LinkByte &b) { b.baud_factor = 1.0 + f.value; }

// The MCU.
void stop_oscillating(const FaultSpec &, Crystal &c) { c.oscillates = false; }
void lose_lock(const FaultSpec &, Pll &p) { p.locks = false; }
void stall_erase(const FaultSpec &f, FlashErase &e) { e.held_until = ns_from_seconds(f.end_s); }
void hold_irq(const FaultSpec &, BlockState &b) { b.irq_held = true; }
void fail_accesses(const FaultSpec &f, BlockState &b) { b.accesses_fail = &f; }

void stop_crystal(FaultActions &a, const FaultSpec &, Time t) { a.stop_crystal(t); }
void reset_mcu(FaultActions &a, const FaultSpec &f, Time) {
    const bool brownout = f.target == "power";  // SRAM does not keep its contents
    a.reset_mcu(brownout ? Stm32f0Rcc::ResetCause::PowerOn : Stm32f0Rcc::ResetCause::Pin, brownout);
}
void flip_parameter_bit(FaultActions &a, const FaultSpec &, Time t) {
    a.flip_flash_bits(kParamPageOffset + kCorruptByte, kCorruptBits);
    a.event(t, "flash", "fault: bit 0 of the parameter page's byte 12 flipped");
}
void refresh_irq(FaultActions &a, const FaultSpec &f, Time t) { a.refresh_irq(Stm32f072::irq_block(f.target)->irq, t); }
}  // namespace

const std::vector<FaultType> &fault_types() {
    static const std::vector<FaultType> types = {
        {"sensor_scale", scale_input},
        {"sensor_bias", offset_input},
        {"sensor_spike", offset_input},  // the loader ends it 6 ms after start_s
        {"sensor_drift", drift_input},
        {"sensor_noise", add_noise},
        {"sensor_saturated", saturate_rate},
        {"sensor_stuck", freeze_samples},
        {"sensor_dropout", stall_samples},
        {"device_absent", leave_bus},
        {"i2c_data_nack", refuse_data},
        {"i2c_corrupt", corrupt_reads},
        {"clock_stretch", stretch_scl},
        {"sda_low", hold_sda},
        {"i2c_bus_held", hold_bus},
        {"i2c_arbitration_lost", lose_arbitration},
        {"i2c_bus_error", glitch_lines},
        {"motor_out", cut_pulse},
        {"esc_stuck", fix_pulse},
        {"weak_motor", weaken_pulse},
        {"link_lost", drop_byte},
        {"link_corrupt", corrupt_byte},
        {"link_delay", delay_message},
        {"link_baud_error", skew_baud},
        {"crystal_failure", stop_oscillating, stop_crystal},
        {"pll_no_lock", lose_lock},
        {"mcu_reset", {}, reset_mcu},
        {"flash_corrupt", {}, flip_parameter_bit},
        {"flash_erase_stuck", stall_erase},
        {"irq_stuck", hold_irq, refresh_irq, refresh_irq},
        {"bus_error", fail_accesses},
    };
    return types;
}

const FaultType *fault_type(const std::string &name) {
    for (const FaultType &t : fault_types())
        if (name == t.name) return &t;
    return nullptr;
}

}  // namespace hil
