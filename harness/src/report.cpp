// SPDX-License-Identifier: MIT
// Multi-bundle report (report.hpp).
#include "report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "evaluate.hpp"
#include "plot.hpp"
#include "runner.hpp"

namespace hil {
namespace {

const char *kColors[] = {"#4477aa", "#ee7733", "#228833", "#cc3311", "#aa3377", "#66ccee", "#bbbbbb", "#222222"};

std::string cell(const nlohmann::json &m, const char *a, const char *b = nullptr) {
    const nlohmann::json *v = m.contains(a) ? &m[a] : nullptr;
    if (v && b) v = v->is_object() && v->contains(b) ? &(*v)[b] : nullptr;
    if (!v || !v->is_number()) return "-";
    std::ostringstream o;
    o.precision(4);
    o << v->get<double>();
    return o.str();
}

struct Run {
    std::string dir, name, verdict;
    Case c;
    Trace tr;
    nlohmann::json metrics;
    std::vector<double> latencies;
};

}  // namespace

void write_multi_report(const std::vector<std::string> &bundles, const std::string &title, const std::string &out_html,
                        const std::vector<std::string> &attachments) {
    std::vector<Run> runs;
    const std::string rigs = Installation::locate().rigs_dir;
    for (const auto &dir : bundles) {
        Run r;
        r.dir = dir;
        r.c = load_bundle_case(dir, rigs);
        r.name = r.c.name;
        r.tr = read_trace(dir + "/trace.csv");
        std::ifstream m(dir + "/metrics.json"), v(dir + "/verdict.json");
        if (!m) throw InputError(dir + "/metrics.json: missing (run `hil evaluate " + dir + "` first)");
        r.metrics = nlohmann::json::parse(m, nullptr, false);
        const nlohmann::json verdict = v ? nlohmann::json::parse(v, nullptr, false) : nlohmann::json();
        r.verdict = verdict.is_object() ? (verdict.value("pass", false) ? "PASS" : "FAIL") : "?";
        r.latencies = period_latencies_us(read_events(dir + "/events.tsv", timing_event_kinds()));
        runs.push_back(std::move(r));
    }
    Panel angle{"Angle about the hinge (true, at the rig)", "rad", {}}, command{"Command u", "normalised", {}},
        pulse{"ESC1 pulse at the pin", "us", {}}, torque{"Disturbance torque", "N m", {}};
    bool any_torque = false;
    for (size_t i = 0; i < runs.size(); ++i) {
        const Run &r = runs[i];
        const std::string color = kColors[i % (sizeof kColors / sizeof kColors[0])];
        const auto &t = r.tr.col.at("t_s");
        if (i == 0 || r.c.reference_shape.size() != runs[0].c.reference_shape.size())
            angle.series.push_back({"reference (" + r.name + ")", "#222222", t, r.tr.col.at("reference_rad"), true});
        angle.series.push_back({r.name, color, t, r.tr.col.at("angle_rad")});
        command.series.push_back({r.name, color, t, r.tr.col.at("fw_command")});
        pulse.series.push_back({r.name, color, t, r.tr.col.at(esc_column(0))});
        torque.series.push_back({r.name, color, t, r.tr.col.at("disturbance_N_m")});
        any_torque = any_torque || !r.c.disturbance.empty();
        for (const auto &f : r.c.faults)
            for (Panel *p : {&angle, &command, &pulse, &torque})
                p->bands.push_back({f.start_s, std::max(f.end_s, f.start_s + 0.01), f.type + " " + f.target});
    }
    std::vector<Panel> panels = {angle, command, pulse};
    if (any_torque) panels.push_back(torque);

    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>" << xml_escape(title) << "</title>\n"
      << "<style>body{font-family:sans-serif;margin:2em;max-width:960px}table{border-collapse:collapse;font-size:13px}"
         "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}td:first-child,th:first-child{text-align:left}"
         ".pass{color:#228833;font-weight:bold}.fail{color:#cc3311;font-weight:bold}</style></head><body>\n"
      << "<h1>" << xml_escape(title) << "</h1>\n<h2>Runs</h2>\n<table><tr><th>case</th><th>verdict</th><th>rise [s]</th>"
         "<th>overshoot [%]</th><th>settle 2 % [s]</th><th>settle 5 % [s]</th><th>sse [rad]</th><th>IAE [rad s]</th>"
         "<th>peak |u|</th><th>worst latency [us]</th><th>margin [us]</th><th>missed</th></tr>\n";
    for (const Run &r : runs) {
        const auto &m = r.metrics;
        h << "<tr><td>" << xml_escape(r.name) << "</td><td class='" << (r.verdict == "PASS" ? "pass" : "fail") << "'>" << r.verdict
          << "</td><td>" << cell(m, "rise_time_s") << "</td><td>" << cell(m, "overshoot_pct") << "</td><td>"
          << cell(m, "settling_time_s") << "</td><td>" << cell(m, "settling_time_5pct_s") << "</td><td>"
          << cell(m, "steady_state_error_rad") << "</td><td>" << cell(m, "iae_rad_s") << "</td><td>" << cell(m, "peak_command")
          << "</td><td>" << cell(m, "deadline", "worst_latency_us") << "</td><td>" << cell(m, "deadline", "margin_us")
          << "</td><td>" << cell(m, "deadline", "missed_periods") << "</td></tr>\n";
    }
    h << "</table>\n<h2>Responses</h2>\n" << svg_line_panels(title, "time [s]", panels) << "\n<h2>Sample-to-actuation latency</h2>\n";
    for (const Run &r : runs)
        h << svg_histogram(r.name + ": latency per period", "latency [us]", r.latencies, 50, kLoopPeriodS * 1e6) << "\n";
    for (const auto &a : attachments) {
        std::ifstream in(a);
        if (!in) throw InputError(a + ": cannot read the attachment");
        std::stringstream text;
        text << in.rdbuf();
        h << "<h2>" << xml_escape(std::filesystem::path(a).filename().string()) << "</h2>\n";
        if (std::filesystem::path(a).extension() == ".svg") h << text.str() << "\n";
        else h << "<pre>" << xml_escape(text.str()) << "</pre>\n";
    }
    h << "<h2>Bundles</h2>\n<ul>\n";
    for (const Run &r : runs) h << "<li>" << xml_escape(r.name) << ": " << xml_escape(r.dir) << " (report.html inside)</li>\n";
    h << "</ul>\n</body></html>\n";
    std::ofstream out(out_html);
    out << h.str();
    if (!out) throw InputError("cannot write " + out_html);
}

}  // namespace hil
