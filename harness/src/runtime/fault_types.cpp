// SPDX-License-Identifier: MIT
// The table of fault types (fault_types.hpp): each effect in a few lines, then the rows, each
// with its schema (what the case loader checks and docs/CASES.md shows) and its effects.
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
    using T = const std::string &;
    const auto sensor = [](T t) { return t == "gyro" || t == "accel" || t == "mag"; };
    const auto imu = [](T t) { return t == "gyro" || t == "accel"; };
    const auto motor = [](T t) { return t.size() == 1 && t[0] >= '1' && t[0] < char('1' + kRigMotors); };
    const auto rx = [](T t) { return t == "rx"; };
    const auto i2c_bus = [](T t) { return t == "i2c1" || t == "i2c2"; };
    const auto irq_block = [](T t) { return Stm32f072::irq_block(t) != nullptr; };
    const auto bus_block = [](T t) { return Stm32f072::irq_block(t) && t.rfind("dma", 0) != 0; };
    static const std::vector<FaultType> types = {
        {"sensor_scale", "gyro or accel", imu, "fraction", -0.9, 10, "scale error: input x (1 + value)",
         scale_input},
        {"sensor_bias", "gyro or accel", imu, "dps (gyro) or g (accel)", -2000, 2000, "added to every axis's input (a spike: a short window)",
         offset_input},
        {"sensor_spike", "gyro or accel", imu, "dps (gyro) or g (accel)", -2000, 2000,
         "added to every axis's input for 6 ms from start_s (a shock; end_s is ignored)",
         offset_input},  // the loader ends it 6 ms after start_s
        {"sensor_drift", "gyro or accel", imu, "dps/s (gyro) or g/s (accel)", -100, 100, "a bias growing from 0 at start_s at this rate",
         drift_input},
        {"sensor_noise", "gyro or accel", imu, "dps or g rms", 0, 1000, "white noise added to the input, a new draw every 100 us",
         add_noise},
        {"sensor_saturated", "gyro", [](T t) { return t == "gyro"; }, nullptr, 0, 0, "X input beyond every full scale",
         saturate_rate},
        {"sensor_stuck", "gyro or accel", imu, nullptr, 0, 0, "new samples repeat the last output",
         freeze_samples},
        {"sensor_dropout", "gyro or accel", imu, nullptr, 0, 0, "no new sample at all (data-ready never set)",
         stall_samples},
        {"device_absent", "gyro, accel or mag", sensor, nullptr, 0, 0,
         "off its bus: on I2C its address is not acknowledged; on SPI it ignores its chip select (MISO undriven)",
         leave_bus},
        {"i2c_data_nack", "gyro, accel or mag (on I2C)", sensor, nullptr, 0, 0, "NACKs the data bytes written to it",
         refuse_data},
        {"i2c_corrupt", "gyro, accel or mag (on I2C)", sensor, nullptr, 0, 0, "every byte it sends has bit 0 flipped",
         corrupt_reads},
        {"clock_stretch", "gyro, accel or mag (on I2C)", sensor, nullptr, 0, 0, "holds SCL low until end_s (a hung bus)",
         stretch_scl},
        {"sda_low", "an I2C bus (i2c1, i2c2, or a sensor's: accel_bus ...)", i2c_bus, nullptr, 0, 0,
         "SDA held low until end_s: no START can be made, the bus stays busy",
         hold_sda},
        {"i2c_bus_held", "an I2C bus (i2c1, i2c2, or a sensor's: accel_bus ...)", i2c_bus, nullptr, 0, 0,
         "another master takes the bus at start_s and holds it until end_s, its transfers chained by a repeated START "
         "every 115 us: the controller, enabled before such a START, reads BUSY (RM0091 26.7.7; PE = 0 clears it until "
         "the next one), and its own START waits for the bus",
         hold_bus},
        {"i2c_arbitration_lost", "an I2C bus (i2c1, i2c2, or a sensor's: accel_bus ...)", i2c_bus, nullptr, 0, 0,
         "another driver pulls SDA low while the MCU sends a 1 (EMI, a second master): each address or byte on "
         "the lines in the window ends in ARLO, the bus released with no STOP (RM0091 26.4.15)",
         lose_arbitration},
        {"i2c_bus_error", "an I2C bus (i2c1, i2c2, or a sensor's: accel_bus ...)", i2c_bus, nullptr, 0, 0,
         "a START or STOP out of place (a glitch while SCL is high): each address or byte in the window ends in "
         "BERR and the bus is released",
         glitch_lines},
        {"motor_out", "a motor: 1, 2, 3 or 4", motor, nullptr, 0, 0, "the ESC sees no PWM signal",
         cut_pulse},
        {"esc_stuck", "a motor: 1, 2, 3 or 4", motor, "us", 0, 3000, "the ESC sees this pulse whatever is sent",
         fix_pulse},
        {"weak_motor", "a motor: 1, 2, 3 or 4", motor, "fraction", 0, 1, "the ESC gets this fraction of its throttle command",
         weaken_pulse},
        {"link_lost", "rx (the bytes the bench sends)", rx, nullptr, 0, 0, "the bytes never arrive",
         drop_byte},
        {"link_corrupt", "rx (the bytes the bench sends)", rx, nullptr, 0, 0, "bit 4 of every byte flipped",
         corrupt_byte},
        {"link_delay", "rx (the bytes the bench sends)", rx, "s", 0, 10, "what is sent in the window arrives this much later",
         delay_message},
        {"link_baud_error", "rx (the bytes the bench sends)", rx, "fraction", -0.5, 0.5,
         "the bench's transmitter runs at (1 + value) x the link's baud; the USART samples each bit at its own rate "
         "(RM0091 27.5.3, 27.5.4: tolerated up to 3.4-4.4 %): past it bits are misread, FE set when the stop bit is "
         "sampled low, NF when a bit's three samples disagree",
         skew_baud},
        {"crystal_failure", "hse (the board's crystal)", [](T t) { return t == "hse"; }, nullptr, 0, 0,
         "the crystal stops oscillating: at start, HSERDY never set and no PLL from HSE; later, the clock security system (CSSON) moves SYSCLK to HSI and raises the NMI",
         stop_oscillating, stop_crystal},
        {"pll_no_lock", "pll (the MCU's PLL)", [](T t) { return t == "pll"; }, nullptr, 0, 0,
         "a PLL switched on in the window does not lock: PLLRDY stays 0 and SYSCLK cannot switch to it (RM0091 6.2.3, 6.2.6); "
         "a PLL locked before start_s keeps its lock",
         lose_lock},
        {"mcu_reset", "pin (NRST) or power (a brown-out: SRAM lost)", [](T t) { return t == "pin" || t == "power"; }, nullptr, 0, 0,
         "a reset at start_s",
         {}, reset_mcu},
        {"flash_corrupt", "params (the parameter page)", [](T t) { return t == "params"; }, nullptr, 0, 0,
         "one bit of the parameter page flipped at start_s",
         {}, flip_parameter_bit},
        {"flash_erase_stuck", "flash (the main flash interface)", [](T t) { return t == "flash"; }, nullptr, 0, 0,
         "a page or mass erase started in the window keeps BSY set until end_s, then ends with EOP (RM0091 3.2.2, 3.5.4); "
         "the bench does not stall the CPU's flash fetches meanwhile (silicon does: code polling BSY from flash stops until the erase ends)",
         stall_erase},
        {"irq_stuck", "a block with an NVIC line: tim1-3, tim14-17, i2c1-2, spi1-2, usart1-2, dma1_ch1, dma1_ch2_3, dma1_ch4_7; "
         "or by its role on the board: esc_timer, link_usart, gyro_bus, accel_bus, mag_bus",
         irq_block, nullptr, 0, 0, "the NVIC line held active (an interrupt storm)",
         hold_irq, refresh_irq, refresh_irq},
        {"bus_error", "a timer, I2C, SPI or USART block (tim3, i2c2, usart1 ...), or by its role: esc_timer, link_usart, gyro_bus ...", bus_block, nullptr, 0, 0,
         "every access to the block is a bus error (HardFault)",
         fail_accesses},
    };
    return types;
}

const FaultType *fault_type(const std::string &name) {
    for (const FaultType &t : fault_types())
        if (name == t.name) return &t;
    return nullptr;
}

}  // namespace hil
