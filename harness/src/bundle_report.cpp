// SPDX-License-Identifier: MIT
// The files a bundle's evaluation leaves beside the recordings (bundle_report.hpp).
#include "bundle_report.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "plot.hpp"

namespace hil {
using nlohmann::json;

namespace {

void write_file(const std::string &path, const std::string &text) {
    std::ofstream out(path);
    if (!out) throw InputError("cannot write " + path);
    out << text;
}

void write_junit(const std::string &dir, const Case &c, const json &criteria, const std::string &error) {
    std::ostringstream x;
    size_t failures = 0;
    for (const auto &cr : criteria) failures += cr["pass"].get<bool>() ? 0 : 1;
    x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
    x << " <testsuite name=\"" << xml_escape(c.name) << "\" tests=\"" << (error.empty() ? criteria.size() : 1)
      << "\" failures=\"" << failures << "\" errors=\"" << (error.empty() ? 0 : 1) << "\">\n";
    if (!error.empty()) {
        x << "  <testcase classname=\"" << xml_escape(c.name) << "\" name=\"run\">\n   <error message=\""
          << xml_escape(error) << "\"/>\n  </testcase>\n";
    }
    for (const auto &cr : criteria) {
        x << "  <testcase classname=\"" << xml_escape(c.name) << "\" name=\"" << xml_escape(cr["name"]) << "\">";
        if (!cr["pass"].get<bool>())
            x << "\n   <failure message=\"" << xml_escape(cr["message"].get<std::string>()) << "\"/>\n  ";
        x << "</testcase>\n";
    }
    x << " </testsuite>\n</testsuites>\n";
    write_file(dir + "/junit.xml", x.str());
}


// A metric as a table shows it: a number to 9 significant digits, which keeps the
// nanosecond of a latency in microseconds (2406.148) and drops the binary double's noise
// (2.053, not 2.0530000000000004); anything else as JSON.
std::string shown(const json &v) {
    if (!v.is_number_float()) return v.dump();
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v.get<double>());
    return b;
}

void write_plots(const std::string &dir, const Case &c, const Evaluation &e) {
    const Trace &tr = e.trace;
    if (tr.rows == 0) return;
    // Every k-th row, k as svg_line_panels would thin 10 kHz of trace to the picture's width:
    // the same points drawn, without copying whole columns into the panels.
    const size_t stride = std::max<size_t>(1, tr.rows / 1800);
    const auto col = [&](const char *n) {
        const auto &v = tr.col.at(n);
        std::vector<double> thin;
        thin.reserve(v.size() / stride + 1);
        for (size_t k = 0; k < v.size(); k += stride) thin.push_back(v[k]);
        return thin;
    };
    const std::vector<double> t = col("t_s");
    std::vector<Panel> panels = {
        {"Angle about the hinge", "rad",
         {{"reference", "#222222", t, col("reference_rad"), true},
          {"true angle (rig)", "#4477aa", t, col("angle_rad")},
          {"firmware estimate y", "#ee7733", t, col("fw_angle_rad")}}},
        {"Command", "u (normalised)", {{"firmware u", "#228833", t, col("fw_command")}}},
        {"ESC pulses at the pins", "us",
         {{"ESC1", "#4477aa", t, col("esc1_us")}, {"ESC3", "#cc3311", t, col("esc3_us")}}},
    };
    if (!c.disturbance.empty())
        panels.push_back({"Disturbance torque", "N m", {{"disturbance", "#aa3377", t, col("disturbance_N_m")}}});
    write_file(dir + "/response.svg", svg_line_panels(c.name + ": response", "time [s]", panels));
    // Open loop (Fig. 1, 3, 4): the measured rate against the observer model's prediction.
    const ModelFit &f = e.fit;
    if (!f.y.empty()) {
        char title[96];
        std::snprintf(title, sizeof title, "Rate: measured and predicted by the rate model (fit %.1f %%)", f.fit_pct);
        write_file(dir + "/model_fit.svg",
                   svg_line_panels(c.name + ": open loop against the model", "time [s]",
                                   {{title, "rad/s", {{"measured (gyro, bias removed)", "#4477aa", f.t, f.y},
                                                      {"model prediction", "#ee7733", f.t, f.ysim, true}}},
                                    {"Excitation (u before the observer)", "normalised", {{"u", "#228833", f.t, f.u}}}}));
    }
    write_file(dir + "/latency.svg", svg_histogram(c.name + ": sample-to-actuation latency per period",
                                                   "latency [us] (gyro data read on its bus -> CCR loaded on the ESC pins)",
                                                   e.latencies_us, 50, kLoopPeriodS * 1e6));
}

// With --coverage: the shares, the link to genhtml's report, the profile's flame graph and
// the deepest stack measured beside the firmware's own watermark. Nothing without it.
std::string coverage_section(const std::string &dir, const json &m) {
    std::ifstream in(dir + "/coverage.json");
    if (!in) return "";
    const json cov = json::parse(in, nullptr, false);
    if (!cov.is_object() || !cov.contains("lines")) return "";
    std::ostringstream h;
    const auto share = [&](const char *k) {
        const json &x = cov[k];
        char b[96];
        std::snprintf(b, sizeof b, "%.1f %% (%llu of %llu)", x.value("pct", 0.0), x.value("hit", 0ull), x.value("found", 0ull));
        return std::string(b);
    };
    h << "<h2>Firmware coverage</h2>\n<table><tr><td>lines</td><td>" << share("lines") << "</td></tr><tr><td>branches (each way)</td><td>"
      << share("branches") << "</td></tr><tr><td>functions</td><td>" << share("functions") << "</td></tr>"
      << "<tr><td>instructions executed</td><td>" << cov.value("instructions", 0ull) << "</td></tr>";
    const json st = cov.value("stack", json::object());
    const long long deepest = st.value("deepest_bytes", -1ll);
    h << "<tr><td>deepest stack (SP-relative stores)</td><td>"
      << (deepest < 0 ? std::string("-") : std::to_string(deepest) + " bytes below the top, in " + xml_escape(st.value("deepest_in", std::string())))
      << "</td></tr>";
    const unsigned long long top = st.value("top", 0ull), bottom = st.value("bottom", 0ull);
    if (deepest >= 0 && bottom && top > bottom)
        h << "<tr><td>stack never touched (measured)</td><td>" << (static_cast<long long>(top - bottom) - deepest)
          << " bytes above _sstack</td></tr>";
    // The deepest call path: the frames that were on the stack when it went deepest.
    const json paths = cov.value("call_paths", json::array());
    const json *deep = nullptr;
    for (const auto &p : paths)
        if (p.value("stack_bytes", -1ll) >= 0 && (!deep || p.value("stack_bytes", -1ll) > deep->value("stack_bytes", -1ll))) deep = &p;
    if (deep) {
        std::string frames;
        for (const auto &f : deep->value("frames", json::array())) frames += (frames.empty() ? "" : " &rarr; ") + xml_escape(f.get<std::string>());
        h << "<tr><td>deepest call path (measured)</td><td>" << deep->value("stack_bytes", -1ll) << " bytes: " << frames << "</td></tr>";
    }
    const json fw = m.value("firmware", json::object());
    if (fw.is_object() && fw.contains("min_stack_free_bytes"))
        h << "<tr><td>the firmware's own watermark</td><td>" << xml_escape(shown(fw["min_stack_free_bytes"])) << " bytes never touched</td></tr>";
    h << "</table>\n<p>" << (std::ifstream(dir + "/coverage_html/index.html") ? "<a href='coverage_html/index.html'>Line, branch and function coverage (genhtml)</a> &middot; " : "")
      << "<a href='coverage.info'>coverage.info</a> (lcov) &middot; <a href='profile.folded'>profile.folded</a> (collapsed stacks)</p>\n"
      << "<h3>Profile: instructions per call path</h3>\n";
    for (const char *f : {"profile.svg", "profile_worst.svg"}) {
        std::ifstream svg(dir + "/" + f);
        if (!svg) continue;
        std::stringstream ss;
        ss << svg.rdbuf();
        h << ss.str() << "\n";
    }
    return h.str();
}

// One self-contained page: verdict, criteria, metrics, and the plots inline.
void write_report(const std::string &dir, const Case &c, const json &m, const Verdict &v) {
    const auto slurp = [&](const std::string &f) {
        std::ifstream in(dir + "/" + f);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    };
    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>" << xml_escape(c.name) << "</title>\n"
      << "<style>body{font-family:sans-serif;margin:2em;max-width:960px}table{border-collapse:collapse}"
      << "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}.pass{color:#228833}.fail{color:#cc3311}</style>"
      << "</head><body>\n<h1>" << xml_escape(c.name) << ": <span class='" << (v.pass ? "pass'>PASS" : "fail'>FAIL")
      << "</span></h1>\n<p>" << xml_escape(c.description) << "</p>\n<h2>Criteria</h2>\n<table><tr><th>criterion</th>"
      << "<th>measured</th><th>limit</th><th>verdict</th></tr>\n";
    for (const auto &cr : v.json["criteria"]) {
        const bool ok = cr["pass"].get<bool>();
        h << "<tr><td>" << xml_escape(cr["name"]) << "</td><td>"
          << (cr["measured"].is_null() ? "-" : number_text(cr["measured"].get<double>())) << "</td><td>"
          << xml_escape(cr["limit"]) << "</td><td class='" << (ok ? "pass'>PASS" : "fail'>FAIL") << "</td></tr>\n";
    }
    h << "</table>\n<h2>Metrics</h2>\n<table>\n";
    for (const auto &[k, val] : m.items()) {
        if (val.is_object()) {
            for (const auto &[k2, v2] : val.items())
                h << "<tr><td>" << xml_escape(k + "." + k2) << "</td><td>" << xml_escape(shown(v2)) << "</td></tr>\n";
        } else {
            h << "<tr><td>" << xml_escape(k) << "</td><td>" << xml_escape(shown(val)) << "</td></tr>\n";
        }
    }
    h << "</table>\n<h2>Response</h2>\n" << slurp("response.svg") << "\n<h2>Timing at the pins</h2>\n"
      << slurp("latency.svg") << "\n" << coverage_section(dir, m) << "<p>Bundle: " << xml_escape(dir) << "</p>\n</body></html>\n";
    write_file(dir + "/report.html", h.str());
}

}  // namespace

Verdict evaluate_bundle(const std::string &dir, const Case &c) {
    const Evaluation e = evaluate(dir, c);
    write_file(dir + "/metrics.json", e.metrics.dump(2) + "\n");
    // The run writes console.txt as the bytes go out; a bundle without one gets it here.
    if (!e.has_console_text) write_file(dir + "/console.txt", console_text(e.console));
    write_file(dir + "/verdict.json", e.verdict.json.dump(2) + "\n");
    write_junit(dir, c, e.verdict.json["criteria"], "");
    write_plots(dir, c, e);
    write_report(dir, c, e.metrics, e.verdict);
    return e.verdict;
}

void write_error_verdict(const std::string &dir, const Case &c, const std::string &error) {
    const json v = {{"case", c.name}, {"pass", false}, {"criteria", json::array()}, {"harness_error", error}};
    write_file(dir + "/verdict.json", v.dump(2) + "\n");
    write_junit(dir, c, json::array(), error);
}

}  // namespace hil
