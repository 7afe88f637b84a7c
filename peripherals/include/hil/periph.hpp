// SPDX-License-Identifier: MIT
// Common ground for the register models: virtual time, the event sink, the
// bus-block interface and the one-shot event scheduler.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hil/register_map.hpp"    // Field, Reg
#include "hil/sensor_signals.hpp"  // Time, kNever, to_seconds

namespace hil {
// Time of `cycles` periods of a clock of `hz`, rounded down to whole ns.
inline Time cycles_to_ns(uint64_t cycles, uint64_t hz) {
    return hz ? static_cast<Time>((static_cast<unsigned __int128>(cycles) * kNsPerS) / hz) : kNever;
}

// The low `bits` bits set (bits 0..32).
constexpr uint32_t low_mask(unsigned bits) { return bits >= 32 ? 0xFFFFFFFFu : (1u << bits) - 1u; }

// The low `bits` bits of v in reverse order (the CRC unit's and SPI's LSB-first reversals).
constexpr uint32_t reverse_bits(uint32_t v, unsigned bits) {
    uint32_t r = 0;
    for (unsigned i = 0; i < bits; ++i) r |= ((v >> i) & 1u) << (bits - 1 - i);
    return r;
}

// How far one report of the bench's gap reaches: the access it was made for, or every
// access to a block the bench leaves out on purpose (USB, CAN, CEC, TSC), which is then
// reported once for the whole block.
enum class GapScope { access, block };

// Where models report what a logic analyser or a debugger would see.
class EventSink {
public:
    virtual ~EventSink() = default;
    // kind: short tag ("i2c", "pwm", "uart_tx", "guest_error", ...); text: details.
    virtual void event(Time t, const char *kind, const std::string &text) = 0;
    // The firmware's mistake (QEMU's LOG_GUEST_ERROR): an access the manual calls invalid or
    // without effect, such as a block whose clock is off, a reserved offset or bit, a write to
    // a read-only register, or a register written while the manual says it must not be.
    virtual void guest_error(Time t, uint32_t addr, const std::string &what) = 0;
    // The bench's gap (QEMU's LOG_UNIMP): a block or a feature the models do not implement,
    // used by an access that silicon would serve.
    virtual void unmodelled(Time t, uint32_t addr, const std::string &what, GapScope scope = GapScope::access) = 0;
    // Whether event() keeps what it is given: a frequent event's text need not be formatted
    // otherwise (a run without recording).
    virtual bool recording() const { return true; }
};

// A block of registers on the system bus.
class BusBlock {
public:
    virtual ~BusBlock() = default;
    virtual const char *name() const = 0;
    // offset from the block's base; size 1, 2 or 4 bytes.
    virtual uint32_t read(uint32_t offset, unsigned size, Time now) = 0;
    virtual void write(uint32_t offset, unsigned size, uint32_t value, Time now) = 0;
    // What an attached debugger reads: the register without the effects of reading it. The
    // default serves blocks whose reads change nothing; a block with a read that does (a data
    // register that clears RXNE or pops a FIFO) overrides it.
    virtual uint32_t peek(uint32_t offset, Time now) { return read(offset, 4, now); }
    // For the fast-forward of polling loops (emulator/overlay/hw/misc/hil_fastfwd.c): whether
    // every read of the register at `offset` from now until `until` returns what peek() returns
    // now and changes nothing, as long as the block's next scheduled event and every write come
    // later (either ends the fast-forward). A model whose value changes at a time it computes
    // rather than schedules (a ready flag, an idle timer) lowers `until` to that time. The
    // default promises nothing: such reads are run, not skipped.
    virtual bool read_is_stable(uint32_t /*offset*/, Time /*now*/, Time & /*until*/) { return false; }
    virtual void reset(Time now) = 0;
};

// One-shot callbacks at virtual times; the owner asks the host for a call at next().
class Scheduler {
public:
    using Id = uint32_t;
    Id add(std::function<void(Time)> fn) {
        slots_.push_back({kNever, std::move(fn)});
        return static_cast<Id>(slots_.size() - 1);
    }
    void at(Id id, Time t) {
        slots_[id].when = t;
        if (t < first_t_ || (t == first_t_ && id < first_id_)) {  // the new earliest (ties: lowest id)
            first_t_ = t;
            first_id_ = id;
        } else if (id == first_id_) {
            stale_ = true;  // the earliest moved later: find it again when asked
        }
    }
    void cancel(Id id) {
        slots_[id].when = kNever;
        if (id == first_id_) stale_ = true;
    }
    // The earliest due time; asked after every bus access, so it is kept, not searched for.
    Time next() const {
        settle();
        return first_t_;
    }
    // Runs every callback due at or before now, earliest first (ties: lowest id).
    void run_due(Time now) {
        for (;;) {
            settle();
            const Time t = first_t_;
            if (t > now) break;
            const Id best = first_id_;
            slots_[best].when = kNever;
            stale_ = true;
            running_at_ = t;
            slots_[best].fn(t);
        }
        running_at_ = kNever;
    }
    // The due time of the callback running now; kNever outside run_due.
    Time running_at() const { return running_at_; }

private:
    struct Slot {
        Time when;
        std::function<void(Time)> fn;
    };
    void settle() const {
        if (!stale_) return;
        first_t_ = kNever;
        first_id_ = 0;
        for (Id i = 0; i < slots_.size(); ++i)
            if (slots_[i].when < first_t_) { first_t_ = slots_[i].when; first_id_ = i; }
        stale_ = false;
    }
    std::vector<Slot> slots_;
    Time running_at_ = kNever;
    // The earliest slot, (kNever, 0) when none is due; exact unless stale_.
    mutable Time first_t_ = kNever;
    mutable Id first_id_ = 0;
    mutable bool stale_ = false;
};

// Which IRQ line a model drives, and the one function that drives it.
using IrqFn = std::function<void(bool level)>;

// The wiring every clocked block shares: its name, its event sink, one scheduler
// slot (the model's next timed event) and the one function that drives its IRQ line.
class TimedBlock : public BusBlock {
public:
    const char *name() const override { return name_; }

protected:
    TimedBlock(const char *name, EventSink &sink, Scheduler &sched, IrqFn irq, std::function<uint64_t()> kernel_hz)
        : name_(name), sink_(sink), sched_(sched), irq_(std::move(irq)), kernel_hz_(std::move(kernel_hz)) {
        event_ = sched_.add([this](Time t) { on_event(t); });
    }
    // The scheduled event is due: settle the model at t, then its IRQ line and next event.
    virtual void on_event(Time t) = 0;
    void drive_irq(bool level) {
        if (level == irq_level_) return;
        irq_level_ = level;
        irq_(level);
    }

    const char *name_;
    EventSink &sink_;
    Scheduler &sched_;
    IrqFn irq_;
    std::function<uint64_t()> kernel_hz_;
    Scheduler::Id event_;

private:
    bool irq_level_ = false;
};

}  // namespace hil
