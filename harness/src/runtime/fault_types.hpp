// SPDX-License-Identifier: MIT
// The fault types: one table, one row per type, with its schema (the targets and the value
// the case loader accepts, what docs/CASES.md says of it) and what the running bench does:
// what happens at the fault's start, at its end, and its lasting effect on what passes the
// one point of the bench it acts at. Linked by the case loader and the in-emulator session
// alike (hil_runconfig), so the documentation is the table that runs.
#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "hil/i2c_bus.hpp"
#include "hil/run_config.hpp"
#include "hil/sensor_truth.hpp"
#include "hil/stm32f0_rcc.hpp"
#include "hil/stm32f0_tim.hpp"

namespace hil {

// What passes each point where faults act; a fault's effect changes it while it is active.

// A sensor's physical input (SI units) at time t, before the chip quantises and saturates it.
struct SensedInput {
    Time t;
    SensorTruth &truth;
    double *axes;         // the sensed vector: truth.rate_rad_s (gyro) or truth.specific_force_m_s2 (accel)
    double unit;          // a fault value's unit in SI: 1 dps in rad/s (gyro), 1 g in m/s^2 (accel)
    bool rate;            // axes are the gyro's angular rates
    uint64_t noise_seed;  // the run's seed
};
// A sensor chip's stream of samples.
struct SampleStream {
    bool frozen = false;   // new samples repeat the last output (data-ready still set)
    bool stalled = false;  // no new sample at all (data-ready never set)
};
// How a device on a bus answers the MCU.
struct DeviceAnswers {
    explicit DeviceAnswers(Time now) : scl_held_until(now) {}
    bool present = true;     // acknowledges its address (on SPI: heeds its chip select)
    bool takes_data = true;  // acknowledges the bytes written to it
    uint8_t read_flips = 0;  // bits flipped in every byte it sends
    Time scl_held_until;     // it holds SCL low until then (now: it does not stretch)
};
// An I2C bus's lines.
struct I2cLines {
    explicit I2cLines(Time now) : t(now), sda_held_until(now), held_until(now) {}
    Time t;
    Time sda_held_until;  // SDA held low until then (now: free)
    Time held_until;      // another master holds the bus until its STOP then (now: none does)
    Time foreign_start = kNever;  // that master's last START at or before t
    I2cBus::LineFault transfer = I2cBus::LineFault::none;  // how an address or byte on the lines ends
};
// The pulse train an ESC input sees.
struct EscPulse {
    PwmWave wave;
    double min_pulse_s;  // the rig's zero-thrust pulse
};
// A byte the bench sends on the link, on its way to the firmware's RX pin.
struct LinkByte {
    uint8_t value = 0;
    bool arrives = true;
    Time delay_ns = 0;  // the message it is part of goes out this much later
    double baud_factor = 1.0;  // the bench's transmitter runs at this multiple of the link's baud
};
// The HSE crystal on the board.
struct Crystal {
    bool oscillates = true;
};
// The MCU's PLL, as it is switched on.
struct Pll {
    bool locks = true;
};
// An erase of the MCU's main flash, as it starts.
struct FlashErase {
    explicit FlashErase(Time now) : held_until(now) {}
    Time held_until;  // BSY stays set until then at least (now: the erase takes its usual time)
};
// A block of the MCU with an NVIC line of its own.
struct BlockState {
    bool irq_held = false;                  // its NVIC line held active
    const FaultSpec *accesses_fail = nullptr;  // the fault answering every access to it with a bus error
};

// The one-shot effects of faults on the board, served by the session.
class FaultActions {
public:
    virtual ~FaultActions() = default;
    virtual void event(Time t, const char *kind, const std::string &text) = 0;
    virtual void stop_crystal(Time t) = 0;  // a crystal that was running stops now
    virtual void reset_mcu(Stm32f0Rcc::ResetCause cause, bool sram_lost) = 0;
    virtual void flip_flash_bits(uint32_t offset, uint8_t bits) = 0;  // main flash, offset from its base
    virtual void refresh_irq(unsigned line, Time t) = 0;  // the NVIC line driven anew (a hold begins or ends)
};

struct FaultType {
    template <class Point>
    using Effect = void (*)(const FaultSpec &, Point &);
    using Action = void (*)(FaultActions &, const FaultSpec &, Time);

    const char *name;  // as a case names it
    // The schema: the loader checks a case's fault against it, `hil schema` documents it.
    const char *targets;                           // what it may act on, in words
    bool (*target_ok)(const std::string &target);  // a target it may act on (a board's alias resolved)
    const char *value_unit;                        // its value's unit; nullptr: it takes no value
    double value_min, value_max;                   // the value's range
    const char *meaning;                           // what it does, in words
    // The lasting effect while the fault is active, on what passes the point it acts at; the
    // point is the effect's type (none: a one-shot fault).
    std::variant<std::monostate, Effect<SensedInput>, Effect<SampleStream>, Effect<DeviceAnswers>, Effect<I2cLines>,
                 Effect<EscPulse>, Effect<LinkByte>, Effect<Crystal>, Effect<Pll>, Effect<FlashErase>, Effect<BlockState>>
        effect;
    Action begins = nullptr;  // at start_s
    Action ends = nullptr;    // at end_s
};

// Every type, in the order their effects apply at a point (a sensor's input: the gain error
// first, then the offsets, noise and saturation); docs/CASES.md lists them in this order.
const std::vector<FaultType> &fault_types();
// The row of a type, or nullptr.
const FaultType *fault_type(const std::string &name);

}  // namespace hil
