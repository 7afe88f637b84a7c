// SPDX-License-Identifier: MIT
// A case's faults on the running bench: each resolved to its row of the fault table once,
// their one-shot effects scheduled, and what passes a point of the bench changed by the
// faults active there.
#pragma once
#include <string_view>
#include <utility>
#include <vector>

#include "fault_types.hpp"
#include "hil/periph.hpp"
#include "hil/stm32f072.hpp"

namespace hil {

class FaultInjector {
public:
    // Throws std::runtime_error for a type the table does not know, or a block fault
    // (irq_stuck, bus_error) whose target is not a block with an NVIC line. `faults` must
    // outlive the injector.
    explicit FaultInjector(const std::vector<FaultSpec> &faults);
    FaultInjector(const FaultInjector &) = delete;  // by_type_ points into armed_
    FaultInjector &operator=(const FaultInjector &) = delete;
    bool any() const { return !armed_.empty(); }

    // Each fault's fault_start and fault_end events, with its one-shot effects.
    void schedule(Scheduler &sched, FaultActions &actions) const;

    // What passes a point at `target` (a sensor, a bus, a motor, rx, hse) at t, changed by
    // the faults active there: of each type, the first the case lists, types in the
    // table's order.
    template <class Point>
    void apply(std::string_view target, Time t, Point &point) const {
        apply_where([target](const Armed &a) { return a.spec->target == target; }, t, point);
    }
    // The same for a block of the MCU, by its NVIC line or by an address inside it.
    BlockState block_with_irq(unsigned line, Time t) const;
    BlockState block_at(uint32_t addr, Time t) const;
    // How an address or byte moving on an I2C bus's lines in [from, to) ends: by the first
    // fault the case lists on the bus whose window overlaps it and that ends it.
    I2cBus::LineFault transfer_fault(std::string_view bus, Time from, Time to) const;
    bool acts_on_lines(std::string_view bus) const;  // a fault of the bus's lines is in the case
    bool has(std::string_view target, std::string_view type) const;  // a fault of this type on target is in the case

private:
    struct Armed {
        const FaultSpec *spec;
        const FaultType *type;
        const Stm32f072::IrqBlock *block;  // the block faults' target
    };
    template <class Point, class Match>
    void apply_where(Match matches, Time t, Point &point) const {
        const double t_s = to_seconds(t);
        for (const auto &[type, faults] : by_type_) {
            const auto *effect = std::get_if<FaultType::Effect<Point>>(&type->effect);
            if (!effect) continue;
            for (const Armed *a : faults)
                if (matches(*a) && a->spec->active(t_s)) {
                    (*effect)(*a->spec, point);
                    break;
                }
        }
    }

    std::vector<Armed> armed_;  // in the case's order
    std::vector<std::pair<const FaultType *, std::vector<const Armed *>>> by_type_;  // the table's order, types the case has
};

}  // namespace hil
