// SPDX-License-Identifier: MIT
// The plant in lockstep with the virtual clock: fixed steps up to the moment something at
// the pins samples or changes it, and a short history for sensors sampling the recent past.
#pragma once
#include <deque>
#include <functional>
#include <memory>

#include "hil/plant.hpp"
#include "hil/run_config.hpp"

namespace hil {

class PlantStepper {
public:
    // The Bullet hinge rig, or the paper's linear model (cfg.plant "linear").
    explicit PlantStepper(const RunConfig &cfg);
    // Takes every whole step up to t (none past it): the plant may be up to one step behind t.
    void advance_to(Time t);
    // The newest state at or before t, of what the IMU feels (the plant first reaches t).
    SensorTruth truth_at(Time t);
    Time now() const { return t_; }
    Time step_ns() const { return step_ns_; }
    Plant &plant() { return *plant_; }

    // Before each step, at its start time (the ESC inputs a fault changes per step).
    std::function<void(Time)> before_step;
    // After each step, at its end time, with the new state (the trace).
    std::function<void(Time, const RigState &)> after_step;

private:
    static constexpr size_t kHistorySteps = 256;
    const RunConfig &cfg_;
    std::unique_ptr<Plant> plant_;
    Time step_ns_;
    Time t_ = 0;
    std::deque<RigState> history_;
};

}  // namespace hil
