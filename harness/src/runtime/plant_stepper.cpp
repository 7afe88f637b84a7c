// SPDX-License-Identifier: MIT
// The plant in lockstep with the virtual clock (plant_stepper.hpp).
#include "plant_stepper.hpp"

#include "../signals.hpp"
#include "hil/hinge_rig.hpp"
#include "hil/linear_model_plant.hpp"
#include "virtual_time.hpp"

namespace hil {

PlantStepper::PlantStepper(const RunConfig &cfg) : cfg_(cfg), step_ns_(ns_from_seconds(cfg.rig.step_s)) {
    if (cfg_.plant == "linear") plant_ = std::make_unique<LinearModelPlant>(cfg_.rig, cfg_.linear, cfg_.initial_angle_rad);
    else plant_ = std::make_unique<HingeRig>(cfg_.rig, cfg_.initial_angle_rad);
    history_.push_back(plant_->state());
}

void PlantStepper::advance_to(Time t) {
    if (cfg_.null_plant) {  // benchmark baseline: time passes, nothing moves, nothing is written
        if (t > t_) t_ = t - (t - t_) % step_ns_;
        return;
    }
    while (t_ + step_ns_ <= t) {
        plant_->set_disturbance(value_at(cfg_.disturbance_N_m, to_seconds(t_), 0.0));
        if (before_step) before_step(t_);
        plant_->step();
        t_ += step_ns_;
        const RigState &s = plant_->state();
        history_.push_back(s);
        if (history_.size() > kHistorySteps) history_.pop_front();
        if (after_step) after_step(t_, s);
    }
}

SensorTruth PlantStepper::truth_at(Time t) {
    advance_to(t);
    // The plant may already be past t: count the steps back to the newest state at or before it.
    const Time newest = t_;
    const Time back = (newest - t) / step_ns_ + ((newest - t) % step_ns_ ? 1 : 0);
    const size_t n = history_.size();
    const size_t idx = static_cast<size_t>(back) < n ? n - 1 - static_cast<size_t>(back) : 0;
    return history_[idx].imu;
}

}  // namespace hil
