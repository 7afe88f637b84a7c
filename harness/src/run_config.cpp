// SPDX-License-Identifier: MIT
// run.json: the resolved run, written by `hil run`, read inside QEMU.
#include "hil/run_config.hpp"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <iterator>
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
json pin_json(const BoardPin &p) { return p.wired() ? json{p.port, p.pin, p.af} : json(); }
BoardPin pin_from(const json &j) {
    if (j.is_null()) return {};
    return {j.at(0).get<int>(), j.at(1).get<unsigned>(), j.at(2).get<unsigned>()};
}
json usart_json(const UsartWiring &u) { return {{"usart", u.usart}, {"tx", pin_json(u.tx)}, {"rx", pin_json(u.rx)}, {"baud", u.baud}}; }
UsartWiring usart_from(const json &j) {
    return {j.at("usart").get<unsigned>(), pin_from(j.at("tx")), pin_from(j.at("rx")), j.at("baud").get<double>()};
}
json named_json(const std::vector<NamedPin> &v) {
    json a = json::array();
    for (const auto &n : v) a.push_back({{"name", n.name}, {"pin", pin_json(n.pin)}, {"active_high", n.active_high}});
    return a;
}
const char *const kAnalogSources[] = {"none", "battery", "fixed"};  // AnalogInput::Source's order
json analog_json(const std::vector<AnalogInput> &v) {
    json a = json::array();
    for (const auto &n : v)
        a.push_back({{"name", n.name}, {"pin", pin_json(n.pin)}, {"source", kAnalogSources[static_cast<int>(n.source)]},
                     {"gain", n.gain}, {"volts", n.volts}});
    return a;
}
std::vector<NamedPin> named_from(const json &j) {
    std::vector<NamedPin> v;
    for (const auto &n : j) v.push_back({n.at("name").get<std::string>(), pin_from(n.at("pin")), n.at("active_high").get<bool>()});
    return v;
}

const char *const kPinKinds[] = {"level", "press", "square", "pwm", "pulses", "sweep", "train"};

json inputs_json(const RunInputs &in) {
    json pins = json::array(), ports = json::array(), sends = json::array(), expects = json::array();
    for (const auto &p : in.pins) {
        pins.push_back({{"kind", kPinKinds[static_cast<int>(p.kind)]}, {"pin", pin_json(p.pin)}, {"label", p.label},
                        {"start_ns", p.start_ns}, {"stop_ns", p.stop_ns}, {"level", p.level}, {"freq_hz", p.freq_hz},
                        {"to_hz", p.to_hz}, {"duty", p.duty}, {"count", p.count}, {"width_ns", p.width_ns}, {"period_ns", p.period_ns}});
        if (p.kind == PinInput::Kind::train) pins.back()["edges_ns"] = p.edges_ns;  // only then: other inputs' run.json as before
    }
    for (const auto &p : in.ports) {
        ports.push_back({{"usart", p.usart}, {"rx", pin_json(p.rx)}, {"tx", pin_json(p.tx)}, {"baud", p.baud}});
        if (!p.is_8n1())
            ports.back()["format"] = {{"data_bits", p.data_bits}, {"parity", p.parity}, {"stop_bits", p.stop_bits}, {"inverted", p.inverted}};
    }
    for (const auto &s : in.sends) sends.push_back({{"usart", s.usart}, {"at_ns", s.at_ns}, {"bytes", s.bytes}, {"what", s.what}});
    for (const auto &e : in.expects)
        expects.push_back({{"usart", e.usart}, {"expect", e.expect}, {"send", e.send}, {"delay_ns", e.delay_ns}, {"what", e.what}});
    json j = {{"pins", pins}, {"ports", ports}, {"sends", sends}, {"expects", expects}};
    if (!in.i2c_masters.empty()) {  // only then: run.json of a case without one stays as it was
        json masters = json::array();
        for (const auto &m : in.i2c_masters)
            masters.push_back({{"bus", m.bus}, {"scl", pin_json(m.scl)}, {"sda", pin_json(m.sda)}, {"at_ns", m.at_ns},
                               {"address", m.address}, {"ten_bit", m.ten_bit}, {"write", m.write}, {"read", m.read},
                               {"bus_hz", m.bus_hz}, {"stretch_timeout_ns", m.stretch_timeout_ns}, {"what", m.what}});
        j["i2c_masters"] = masters;
    }
    return j;
}

RunInputs inputs_from(const json &j) {
    RunInputs in;
    for (const auto &p : j.at("pins")) {
        PinInput x;
        const std::string kind = p.at("kind").get<std::string>();
        const auto it = std::find(std::begin(kPinKinds), std::end(kPinKinds), kind);
        if (it == std::end(kPinKinds)) throw std::runtime_error("run.json: unknown pin input kind " + kind);
        x.kind = static_cast<PinInput::Kind>(it - std::begin(kPinKinds));
        x.pin = pin_from(p.at("pin"));
        x.label = p.at("label").get<std::string>();
        x.start_ns = p.at("start_ns").get<int64_t>();
        x.stop_ns = p.at("stop_ns").get<int64_t>();
        x.level = p.at("level").get<int>();
        x.freq_hz = p.at("freq_hz").get<double>();
        x.to_hz = p.at("to_hz").get<double>();
        x.duty = p.at("duty").get<double>();
        x.count = p.at("count").get<uint64_t>();
        x.width_ns = p.at("width_ns").get<int64_t>();
        x.period_ns = p.at("period_ns").get<int64_t>();
        if (p.contains("edges_ns")) x.edges_ns = p.at("edges_ns").get<std::vector<int64_t>>();
        in.pins.push_back(x);
    }
    for (const auto &p : j.at("ports")) {
        SerialPort x;
        x.usart = p.at("usart").get<unsigned>();
        x.rx = pin_from(p.at("rx"));
        x.tx = pin_from(p.at("tx"));
        x.baud = p.at("baud").get<double>();
        if (p.contains("format")) {
            const json &f = p.at("format");
            x.data_bits = f.at("data_bits").get<unsigned>();
            x.parity = f.at("parity").get<unsigned>();
            x.stop_bits = f.at("stop_bits").get<double>();
            x.inverted = f.at("inverted").get<bool>();
        }
        in.ports.push_back(x);
    }
    for (const auto &s : j.at("sends"))
        in.sends.push_back({s.at("usart").get<unsigned>(), s.at("at_ns").get<int64_t>(), s.at("bytes").get<std::vector<uint8_t>>(),
                            s.at("what").get<std::string>()});
    for (const auto &e : j.at("expects"))
        in.expects.push_back({e.at("usart").get<unsigned>(), e.at("expect").get<std::string>(), e.at("send").get<std::vector<uint8_t>>(),
                              e.at("delay_ns").get<int64_t>(), e.at("what").get<std::string>()});
    if (j.contains("i2c_masters"))
        for (const auto &m : j.at("i2c_masters")) {
            I2cMasterInput x;
            x.bus = m.at("bus").get<unsigned>();
            x.scl = pin_from(m.at("scl"));
            x.sda = pin_from(m.at("sda"));
            x.at_ns = m.at("at_ns").get<int64_t>();
            x.address = m.at("address").get<uint16_t>();
            x.ten_bit = m.at("ten_bit").get<bool>();
            x.write = m.at("write").get<std::vector<uint8_t>>();
            x.read = m.at("read").get<unsigned>();
            x.bus_hz = m.at("bus_hz").get<double>();
            x.stretch_timeout_ns = m.at("stretch_timeout_ns").get<int64_t>();
            x.what = m.at("what").get<std::string>();
            in.i2c_masters.push_back(x);
        }
    return in;
}

json board_json(const Board &b) {
    json escs = json::array(), sensors = json::array(), buses = json::array();
    for (const auto &e : b.escs)
        escs.push_back({{"motor", e.motor}, {"timer", e.timer}, {"channel", e.channel}, {"pin", pin_json(e.pin)}, {"protocol", e.protocol}});
    for (const auto &s : b.sensors) {
        json other = json::array();
        for (const auto &[name, pin] : s.other_pins) other.push_back({name, pin_json(pin)});
        sensors.push_back({{"role", s.role}, {"chip", s.chip}, {"bus", s.bus}, {"address", s.address}, {"cs", pin_json(s.cs)},
                           {"data_ready", pin_json(s.data_ready)}, {"other_pins", other}, {"axes", s.axes}});
    }
    for (const auto &w : b.buses)
        buses.push_back({{"bus", w.bus}, {"scl", pin_json(w.scl)}, {"sda", pin_json(w.sda)}, {"sck", pin_json(w.sck)},
                         {"miso", pin_json(w.miso)}, {"mosi", pin_json(w.mosi)}});
    return {{"name", b.name}, {"description", b.description}, {"mcu", b.mcu}, {"file", b.file}, {"crystal_hz", b.crystal_hz},
            {"escs", escs}, {"sensors", sensors}, {"buses", buses}, {"link", usart_json(b.link)}, {"console", usart_json(b.console)},
            {"leds", named_json(b.leds)}, {"buttons", named_json(b.buttons)}, {"analog", analog_json(b.analog)},
            {"debug", named_json(b.debug)}};
}

Board board_from_json(const json &j) {
    Board b;
    b.name = j.at("name").get<std::string>();
    b.description = j.at("description").get<std::string>();
    b.mcu = j.at("mcu").get<std::string>();
    b.file = j.at("file").get<std::string>();
    b.crystal_hz = j.at("crystal_hz").get<uint64_t>();
    for (const auto &e : j.at("escs"))
        b.escs.push_back({e.at("motor").get<unsigned>(), e.at("timer").get<unsigned>(), e.at("channel").get<unsigned>(),
                          pin_from(e.at("pin")), e.at("protocol").get<std::string>()});
    for (const auto &s : j.at("sensors")) {
        SensorWiring w;
        w.role = s.at("role").get<std::string>();
        w.chip = s.at("chip").get<std::string>();
        w.bus = s.at("bus").get<std::string>();
        w.address = s.at("address").get<unsigned>();
        w.cs = pin_from(s.at("cs"));
        w.data_ready = pin_from(s.at("data_ready"));
        for (const auto &o : s.at("other_pins")) w.other_pins.push_back({o.at(0).get<std::string>(), pin_from(o.at(1))});
        w.axes = s.at("axes").get<std::array<int, 3>>();
        b.sensors.push_back(w);
    }
    for (const auto &w : j.at("buses"))
        b.buses.push_back({w.at("bus").get<std::string>(), pin_from(w.at("scl")), pin_from(w.at("sda")), pin_from(w.at("sck")),
                           pin_from(w.at("miso")), pin_from(w.at("mosi"))});
    b.link = usart_from(j.at("link"));
    b.console = usart_from(j.at("console"));
    b.leds = named_from(j.at("leds"));
    b.buttons = named_from(j.at("buttons"));
    for (const auto &a : j.at("analog")) {
        const std::string src = a.at("source").get<std::string>();
        const auto it = std::find(std::begin(kAnalogSources), std::end(kAnalogSources), src);
        if (it == std::end(kAnalogSources)) throw std::runtime_error("run.json: unknown analog source " + src);
        b.analog.push_back({a.at("name").get<std::string>(), pin_from(a.at("pin")),
                            static_cast<AnalogInput::Source>(it - std::begin(kAnalogSources)), a.at("gain").get<double>(),
                            a.at("volts").get<double>()});
    }
    b.debug = named_from(j.at("debug"));
    return b;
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
        {"board", board_json(c.board)},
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
    if (!c.inputs.empty()) j["inputs"] = inputs_json(c.inputs);  // absent otherwise: run.json as before inputs existed
    if (!c.trace_pins.empty()) j["trace_pins"] = named_json(c.trace_pins);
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
        c.board = board_from_json(j.at("board"));
        for (const auto &t : j.at("link_tx"))
            c.link_tx.push_back({t.at("t_ns").get<int64_t>(), t.at("bytes").get<std::vector<uint8_t>>(), t.at("what").get<std::string>()});
        c.reference_rad = timed_from(j.at("reference_rad"));
        c.disturbance_N_m = timed_from(j.at("disturbance_N_m"));
        for (const auto &f : j.at("faults"))
            c.faults.push_back({f.at("type").get<std::string>(), f.at("target").get<std::string>(),
                                f.at("start_s").get<double>(), f.at("end_s").get<double>(), f.at("value").get<double>()});
        if (j.contains("inputs")) c.inputs = inputs_from(j.at("inputs"));
        if (j.contains("trace_pins")) c.trace_pins = named_from(j.at("trace_pins"));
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
