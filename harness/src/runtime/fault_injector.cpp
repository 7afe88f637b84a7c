// SPDX-License-Identifier: MIT
// A case's faults on the running bench (fault_injector.hpp).
#include "fault_injector.hpp"

#include <stdexcept>

#include "virtual_time.hpp"

namespace hil {

namespace {
constexpr uint32_t kBlockBytes = 0x400;  // every block of the bus map is 1 KiB (RM0091 2.2.2)
}  // namespace

FaultInjector::FaultInjector(const std::vector<FaultSpec> &faults) {
    armed_.reserve(faults.size());  // by_type_ points into it
    for (const FaultSpec &f : faults) {
        const FaultType *type = fault_type(f.type);
        if (!type) throw std::runtime_error("run configuration: unknown fault type '" + f.type + "'");
        const Stm32f072::IrqBlock *block = nullptr;
        if (std::holds_alternative<FaultType::Effect<BlockState>>(type->effect)) {
            block = Stm32f072::irq_block(f.target);
            if (!block) throw std::runtime_error("run configuration: fault " + f.type + " targets '" + f.target + "', not a block with an NVIC line");
        }
        armed_.push_back({&f, type, block});
    }
    for (const FaultType &type : fault_types()) {
        std::vector<const Armed *> of_type;
        for (const Armed &a : armed_)
            if (a.type == &type) of_type.push_back(&a);
        if (!of_type.empty()) by_type_.emplace_back(&type, std::move(of_type));
    }
}

void FaultInjector::schedule(Scheduler &sched, FaultActions &actions) const {
    for (const Armed &a : armed_) {
        const std::string what = a.spec->type + " " + a.spec->target;
        sched.at(sched.add([&actions, what, a](Time t) {
                     actions.event(t, "fault_start", what);
                     if (a.type->begins) a.type->begins(actions, *a.spec, t);
                 }),
                 ns_from_seconds(a.spec->start_s));
        sched.at(sched.add([&actions, what, a](Time t) {
                     actions.event(t, "fault_end", what);
                     if (a.type->ends) a.type->ends(actions, *a.spec, t);
                 }),
                 ns_from_seconds(a.spec->end_s));
    }
}

BlockState FaultInjector::block_with_irq(unsigned line, Time t) const {
    BlockState b;
    apply_where([line](const Armed &a) { return a.block && a.block->irq == line; }, t, b);
    return b;
}

BlockState FaultInjector::block_at(uint32_t addr, Time t) const {
    BlockState b;
    apply_where([addr](const Armed &a) { return a.block && addr >= a.block->base && addr < a.block->base + kBlockBytes; }, t, b);
    return b;
}

I2cBus::LineFault FaultInjector::transfer_fault(std::string_view bus, Time from, Time to) const {
    const double from_s = to_seconds(from), to_s = to_seconds(to);
    I2cLines lines(from);
    for (const Armed &a : armed_) {
        const auto *effect = std::get_if<FaultType::Effect<I2cLines>>(&a.type->effect);
        if (!effect || a.spec->target != bus || a.spec->end_s <= from_s || a.spec->start_s >= to_s) continue;
        (*effect)(*a.spec, lines);
        if (lines.transfer != I2cBus::LineFault::none) return lines.transfer;
    }
    return I2cBus::LineFault::none;
}

bool FaultInjector::has(std::string_view target, std::string_view type) const {
    for (const Armed &a : armed_)
        if (a.spec->target == target && a.spec->type == type) return true;
    return false;
}

bool FaultInjector::acts_on_lines(std::string_view bus) const {
    for (const Armed &a : armed_)
        if (a.spec->target == bus && std::holds_alternative<FaultType::Effect<I2cLines>>(a.type->effect)) return true;
    return false;
}

}  // namespace hil
