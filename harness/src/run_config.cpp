// SPDX-License-Identifier: MIT
// run.json: the resolved run, written by `hil run`, read inside QEMU.
#include "hil/run_config.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace hil {
using nlohmann::json;

namespace {
json axis_json(const AxisErrorModel &a) {
    return {{"bias", a.bias}, {"scale_error", a.scale_error}, {"noise_density", a.noise_density}, {"cross_axis", a.cross_axis}};
}
AxisErrorModel axis_from(const json &j) {
    return {j.at("bias").get<double>(), j.at("scale_error").get<double>(), j.at("noise_density").get<double>(),
            j.at("cross_axis").get<double>()};
}
json timed_json(const std::vector<TimedValue> &v) {
    json a = json::array();
    for (const auto &x : v) a.push_back({x.t_s, x.value});
    return a;
}
std::vector<TimedValue> timed_from(const json &j) {
    std::vector<TimedValue> v;
    for (const auto &x : j) v.push_back({x.at(0).get<double>(), x.at(1).get<double>()});
    return v;
}
}  // namespace

std::string to_json(const RunConfig &c) {
    json rig = json::object();
    for (const auto &s : rig_param_specs()) rig[s.name] = c.rig.*(s.field);
    json gyro = json::array(), accel = json::array(), mag = json::array();
    for (int a = 0; a < 3; ++a) {
        gyro.push_back(axis_json(c.gyro.axis[a]));
        accel.push_back(axis_json(c.imu.accel[a]));
        mag.push_back(axis_json(c.imu.mag[a]));
    }
    json faults = json::array();
    for (const auto &f : c.faults)
        faults.push_back({{"type", f.type}, {"target", f.target}, {"start_s", f.start_s}, {"end_s", f.end_s}, {"value", f.value}});
    json tx = json::array();
    for (const auto &t : c.link_tx) tx.push_back({{"t_ns", t.t_ns}, {"bytes", t.bytes}, {"what", t.what}});
    json j = {
        {"bundle_dir", c.bundle_dir},
        {"duration_s", c.duration_s},
        {"seed", c.seed},
        {"rig", rig},
        {"plant", c.plant},
        {"linear", {{"b0", c.linear.b0}, {"a1", c.linear.a1}, {"a0", c.linear.a0}, {"period_s", c.linear.period_s}}},
        {"initial_angle_rad", c.initial_angle_rad},
        {"gyro", {{"axis", gyro}, {"seed", c.gyro.seed}}},
        {"imu", {{"accel", accel}, {"mag", mag}, {"seed", c.imu.seed}}},
        {"link_baud", c.link_baud},
        {"link_tx", tx},
        {"reference_rad", timed_json(c.reference_rad)},
        {"disturbance_N_m", timed_json(c.disturbance_N_m)},
        {"faults", faults},
        {"record", c.record},
        {"null_plant", c.null_plant},
        {"max_file_bytes", c.max_file_bytes},
        {"max_bundle_bytes", c.max_bundle_bytes},
        {"wall_timeout_s", c.wall_timeout_s},
        {"parent_pid", c.parent_pid},
    };
    if (c.gyro_bus != "i2c1") j["gyro_bus"] = c.gyro_bus;  // absent for the default: run.json as before
    return j.dump(1);
}

RunConfig run_config_from_json(const std::string &text) {
    try {
        const json j = json::parse(text);
        RunConfig c;
        c.bundle_dir = j.at("bundle_dir").get<std::string>();
        c.duration_s = j.at("duration_s").get<double>();
        c.seed = j.at("seed").get<uint64_t>();
        for (const auto &s : rig_param_specs()) c.rig.*(s.field) = j.at("rig").at(s.name).get<double>();
        c.plant = j.at("plant").get<std::string>();
        const json &lin = j.at("linear");
        c.linear = {lin.at("b0").get<double>(), lin.at("a1").get<double>(), lin.at("a0").get<double>(),
                    lin.at("period_s").get<double>()};
        c.initial_angle_rad = j.at("initial_angle_rad").get<double>();
        for (int a = 0; a < 3; ++a) {
            c.gyro.axis[a] = axis_from(j.at("gyro").at("axis").at(a));
            c.imu.accel[a] = axis_from(j.at("imu").at("accel").at(a));
            c.imu.mag[a] = axis_from(j.at("imu").at("mag").at(a));
        }
        c.gyro.seed = j.at("gyro").at("seed").get<uint64_t>();
        c.imu.seed = j.at("imu").at("seed").get<uint64_t>();
        c.link_baud = j.at("link_baud").get<double>();
        c.gyro_bus = j.value("gyro_bus", std::string("i2c1"));
        for (const auto &t : j.at("link_tx"))
            c.link_tx.push_back({t.at("t_ns").get<int64_t>(), t.at("bytes").get<std::vector<uint8_t>>(), t.at("what").get<std::string>()});
        c.reference_rad = timed_from(j.at("reference_rad"));
        c.disturbance_N_m = timed_from(j.at("disturbance_N_m"));
        for (const auto &f : j.at("faults"))
            c.faults.push_back({f.at("type").get<std::string>(), f.at("target").get<std::string>(),
                                f.at("start_s").get<double>(), f.at("end_s").get<double>(), f.at("value").get<double>()});
        c.record = j.at("record").get<bool>();
        c.null_plant = j.at("null_plant").get<bool>();
        c.max_file_bytes = j.at("max_file_bytes").get<uint64_t>();
        c.max_bundle_bytes = j.at("max_bundle_bytes").get<uint64_t>();
        c.wall_timeout_s = j.at("wall_timeout_s").get<double>();
        c.parent_pid = j.at("parent_pid").get<int64_t>();
        return c;
    } catch (const json::exception &e) {
        throw std::runtime_error(std::string("run.json: ") + e.what());
    }
}

}  // namespace hil
