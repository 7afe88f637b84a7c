// SPDX-License-Identifier: MIT
// hil: the bench's command line. `hil run CASE` runs one case on the emulated
// rig and judges it; `hil evaluate BUNDLE` re-judges a stored bundle. The commands
// over many runs (suite, gate, merge, sweep, search) are in cli_suite.cpp, tune in cli_tune.cpp; the options
// they share, the help layout and usage errors in cli_options.cpp.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <tuple>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "board_file.hpp"
#include "board_header.hpp"
#include "campaign_stats.hpp"
#include "case_file.hpp"
#include "case_matrix.hpp"
#include "children.hpp"
#include "cli.hpp"
#include "cli_options.hpp"
#include "cli_tune.hpp"
#include "link_protocol.hpp"
#include "bundle_report.hpp"
#include "export.hpp"
#include "report.hpp"
#include "runtime/fault_types.hpp"
#include "identify.hpp"
#include "plot.hpp"
#include "image.hpp"
#include "coverage.hpp"
#include "runner.hpp"

namespace fs = std::filesystem;
using namespace hil;

namespace {

const char *kSummary = "hilbench: firmware cases on the emulated rig, suites over them, the release gate, reports";
const char *kVersion = "hil 0.1 (hilbench)";
const char *kExitStatus =
    "exit status: 0 every criterion passed, 1 a criterion failed,\n"
    "             2 harness error (bad case, bad image, emulator died or hung), 64 usage error\n"
    "`hil COMMAND --help` or `hil help COMMAND`: a command's arguments and options";

const char *kRunDetails =
    "Runs the firmware image on qemu-system-arm -M stm32f072-rig with the case's rig,\n"
    "references, disturbances and link commands, then evaluates the case's criteria.\n"
    "\n"
    "The bundle holds: case.yaml (copy), board.yaml (if given by path or --board), run.json\n"
    "(resolved run), image.bin, trace.csv, events.tsv, uartN_tx.tsv (the link USART's bytes:\n"
    "uart1_tx.tsv on USART1), console.txt, qemu.log, status.json, metrics.json, verdict.json,\n"
    "junit.xml, the plots and report.html.";

void print_summary(const nlohmann::json &m, const Verdict &v, const std::string &dir, double wall_s, bool quiet) {
    if (!quiet) {
        const auto show = [&](const char *k, const nlohmann::json &x) {
            if (x.is_null()) std::printf("  %-26s -\n", k);
            else if (x.is_number_float()) std::printf("  %-26s %.6g\n", k, x.get<double>());
            else std::printf("  %-26s %s\n", k, x.dump().c_str());
        };
        std::printf("metrics:\n");
        for (const char *k : {"rise_time_s", "overshoot_pct", "settling_time_s", "settling_time_5pct_s",
                              "steady_state_error_rad", "iae_rad_s", "peak_command", "guest_errors", "unmodelled_accesses",
                              "resets"})
            show(k, m[k]);
        for (const char *k : {"failsafe_latency_ms", "recovery_ms"})
            if (!m[k].is_null()) show(k, m[k]);
        const auto &d = m["deadline"];
        if (d.is_object() && !d.value("judged", true))
            std::printf("  %-26s not judged: %s\n", "deadline", d.value("why", std::string()).c_str());
        else
            for (const char *k : {"periods", "missed_periods", "worst_latency_us", "p99_latency_us", "mean_latency_us"})
                show((std::string("deadline.") + k).c_str(), d.value(k, nlohmann::json()));
        // The first few of each (the firmware's mistakes; the bench's gaps), from the event log.
        for (const auto &[count, tag, label] : {std::tuple{"guest_errors", "\tguest_error\t", "guest error"},
                                                std::tuple{"unmodelled_accesses", "\tunmodelled\t", "unmodelled"}}) {
            if (m.value(count, 0) == 0) continue;
            std::ifstream ev(dir + "/events.tsv");
            std::string line;
            int shown = 0;
            const size_t skip = std::strlen(tag);
            while (std::getline(ev, line) && shown < 5)
                if (const size_t at = line.find(tag); at != std::string::npos) {
                    std::printf("  %s: %s\n", label, line.substr(at + skip).c_str());
                    ++shown;
                }
        }
        std::printf("criteria:\n");
        for (const auto &c : v.json["criteria"])
            std::printf("  %s %s\n", c["pass"].get<bool>() ? "PASS" : "FAIL", c["message"].get<std::string>().c_str());
        const double virt = m.value("virtual_s", 0.0);
        std::printf("run: %.3f s virtual in %.3f s wall (%.1fx real time)\n", virt, wall_s, wall_s > 0 ? virt / wall_s : 0.0);
        std::printf("bundle: %s\n", dir.c_str());
    }
    std::printf("%s: %s\n", v.json["case"].get<std::string>().c_str(), v.pass ? "PASS" : "FAIL");
}

// --param NAME=VALUE: a firmware parameter and its value; "" or why the text is not one.
std::string parse_param(const std::string &text, std::string &name, double &value) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos) return text + " is not NAME=VALUE";
    name = text.substr(0, eq);
    const std::string number = text.substr(eq + 1);
    const hlink::ParamSpec *spec = hlink::param_spec(name.c_str());
    if (!spec) return text + ": unknown firmware parameter";
    char *end = nullptr;
    value = std::strtod(number.c_str(), &end);
    if (number.empty() || *end || !hlink::param_in_range(*spec, static_cast<float>(value)))
        return text + ": value out of its range (see firmware/LINK.md)";
    return "";
}

struct RunOptions {
    std::string case_path, out, image_override;
    bool quiet = false, null_plant = false, no_record = false, coverage = false, no_coverage_html = false;
    std::string profile_function;  // --profile-function (implies --coverage)
    std::string fast_forward = "on";  // --fast-forward on|off
    CaseOptions case_options;
    unsigned gdb_port = 0, instruction_ns = 0;
    std::vector<std::string> params;  // NAME=VALUE, each checked by parse_param
    long instance = -1;               // --instance K: a matrix case's instance K
};

// The case to run: the file, or instance K of its matrix (its YAML, and its record for
// the bundle's instance.json). Throws InputError; a matrix without --instance (or the
// reverse) is a usage error: returns kUsage with the reason in `usage`.
struct CaseToRun {
    Case c;
    std::string text;      // the case file as it ran (case.yaml)
    nlohmann::json instance;  // instance.json, or null
};
int load_case_to_run(const RunOptions &o, const std::string &rigs_dir, CaseToRun &run, std::string &usage) {
    const std::string &path = o.case_path;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such case file (or not a regular file)");
    if (fs::file_size(path, ec) > (1u << 20)) throw InputError(path + ": larger than 1 MiB; not a case file");
    run.text = read_small_file(path);
    const Reader r(path);
    const YAML::Node root = load_yaml(r, run.text);
    const CaseMatrix m = read_matrix(r, root);
    if (!m.present) {
        if (o.instance >= 0) return usage = path + " has no matrix: --instance is for a matrix case", kUsage;
        run.c = parse_case(run.text, path, rigs_dir, o.case_options);
        return kPass;
    }
    if (o.instance < 0 || static_cast<size_t>(o.instance) >= m.instances)
        return usage = path + ":" + std::to_string(m.line) + ": a matrix of " + std::to_string(m.instances) + " instances: --instance K with 0 <= K < " +
                       std::to_string(m.instances) + " runs one of them, hil suite or hil gate all",
               kUsage;
    const Case base = parse_case(matrix_base_yaml(root), path, rigs_dir, o.case_options);
    const MatrixInstance inst = matrix_instance(r, root, m, static_cast<size_t>(o.instance), base);
    try {
        run.c = parse_case(inst.yaml, path, rigs_dir, o.case_options);
    } catch (const InputError &e) {
        std::string why = e.what();
        const size_t colon = why.find(": ", path.size());  // "PATH:LINE: why": the line is the instance's own
        std::string values;
        for (const auto &[p, v] : inst.values) values += (values.empty() ? "" : ", ") + p + " = " + v;
        throw InputError(path + ":" + std::to_string(m.line) + ": matrix instance " + inst.name + " (" + values +
                         "): " + (colon == std::string::npos ? why : why.substr(colon + 2)));
    }
    run.text = inst.yaml;
    run.instance = instance_record(m, inst, run.c);
    return kPass;
}

int cmd_run(const RunOptions &o) {
    std::string out = o.out;
    const CaseOptions &case_options = o.case_options;
    const Installation inst = Installation::locate();
    CaseToRun to_run;
    try {
        std::string usage;
        if (load_case_to_run(o, inst.rigs_dir, to_run, usage) == kUsage) {
            std::fprintf(stderr, "hil run: %s\n", usage.c_str());
            return kUsage;
        }
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil: bad case: %s\n", e.what());
        return kHarnessError;
    }
    Case &c = to_run.c;
    stop_children_on_signals(SIGKILL);  // Ctrl-C or a CI cancel takes QEMU down with the run
    c.null_plant = o.null_plant;
    c.record = !o.no_record;
    c.gdb_port = o.gdb_port;
    c.coverage = c.coverage || o.coverage || !o.profile_function.empty();
    c.fast_forward = o.fast_forward == "on";
    for (const std::string &text : o.params) {
        std::string name;
        double value = 0;
        parse_param(text, name, value);
        c.params[name] = value;
    }
    if (o.instruction_ns) c.instruction_ns = o.instruction_ns;
    if (out.empty()) out = "out/" + c.name;  // a checked name: no '/', no leading '.'

    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) { std::fprintf(stderr, "hil: cannot create bundle folder %s: %s\n", out.c_str(), ec.message().c_str()); return kHarnessError; }
    out = fs::absolute(out).lexically_normal().string();
    std::ofstream(out + "/case.yaml", std::ios::binary) << to_run.text;  // a matrix instance: its own YAML
    if (to_run.instance.is_null()) fs::remove(out + "/instance.json", ec);
    else std::ofstream(out + "/instance.json") << to_run.instance.dump(2) << "\n";
    // A rig or board the case names by path travels with it: `hil evaluate` reads the copies.
    const bool board_as_named = is_preset_name(c.board_ref) && case_options.board_override.empty();
    for (const auto &[named, file, copy] : {std::tuple{is_preset_name(c.rig_preset), c.rig_file, "rig.yaml"},
                                            std::tuple{board_as_named, c.board.file, "board.yaml"}}) {
        if (named) fs::remove(out + "/" + copy, ec);
        else fs::copy_file(file, out + "/" + copy, fs::copy_options::overwrite_existing, ec);
    }
    for (const char *f : {"metrics.json", "verdict.json", "junit.xml", "status.json", "coverage.raw", "coverage.info", "coverage.json",
                          "profile.folded", "profile.svg", "profile_worst.folded", "profile_worst.svg", "coverage_html.log"})
        fs::remove(out + "/" + f, ec);
    fs::remove_all(out + "/coverage_html", ec);
    const std::string image_path = !o.image_override.empty() ? o.image_override : (!c.image.empty() ? c.image : inst.firmware);
    FlashImage image;
    try {
        image = load_image(image_path);
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil: bad image: %s\n", e.what());
        write_error_verdict(out, c, std::string("bad image: ") + e.what());
        return kHarnessError;
    }
    if (!o.quiet) std::printf("case %s: image %s (%s, %zu bytes, sha256 %.16s...)\n", c.name.c_str(), image_path.c_str(),
                            image.format.c_str(), image.flash.size(), image.sha256.c_str());
    if (c.coverage && image.format != "elf") {
        const std::string why = "coverage needs the ELF image (its symbols and DWARF lines), not " + image.format + ": " + image_path;
        std::fprintf(stderr, "hil: %s\n", why.c_str());
        write_error_verdict(out, c, why);
        return kHarnessError;
    }
    if (c.coverage) {
        try {
            c.switch_helpers = switch_helpers(image_path);
        } catch (const InputError &e) {
            std::fprintf(stderr, "hil: coverage: %s\n", e.what());
            write_error_verdict(out, c, std::string("coverage: ") + e.what());
            return kHarnessError;
        }
    }
    if (!o.profile_function.empty()) {
        try {
            c.profile_function = o.profile_function;
            const size_t dots = o.profile_function.find("..");
            c.profile_entry = function_entry(image_path, o.profile_function.substr(0, dots));
            if (dots != std::string::npos) c.profile_until = function_entry(image_path, o.profile_function.substr(dots + 2));
        } catch (const InputError &e) {
            const std::string why = std::string("--profile-function: ") + e.what();
            std::fprintf(stderr, "hil: %s\n", why.c_str());
            write_error_verdict(out, c, why);
            return kHarnessError;
        }
    }
    c.image = image_path;  // what ran (and what gdb should load for --gdb)
    RunOutcome run = run_emulator(inst, c, image, out);
    if (run.ok && c.record) {
        if (const std::string why = unjudgeable_bundle(out, c); !why.empty()) run = {false, why, run.wall_s};
    }
    if (!run.ok) {
        std::fprintf(stderr, "hil: %s\n", run.error.c_str());
        write_error_verdict(out, c, run.error);
        return kHarnessError;
    }
    if (c.coverage) {
        try {
            const Coverage cov = map_coverage(image_path, read_raw_coverage(out + "/coverage.raw"), c.profile_function);
            const std::string html = write_coverage_files(out, cov, c.name, c.instruction_ns, !o.no_coverage_html);
            CoverageSummary s;
            coverage_summary(cov, "", "", s);
            if (!o.quiet)
                std::printf("coverage: lines %.1f %% (%llu of %llu), branches %.1f %% (%llu of %llu), functions %.1f %% (%llu of %llu); %s\n",
                            s.lines.pct(), static_cast<unsigned long long>(s.lines.hit), static_cast<unsigned long long>(s.lines.found),
                            s.branches.pct(), static_cast<unsigned long long>(s.branches.hit), static_cast<unsigned long long>(s.branches.found),
                            s.functions.pct(), static_cast<unsigned long long>(s.functions.hit), static_cast<unsigned long long>(s.functions.found),
                            !html.empty() ? html.c_str() : o.no_coverage_html ? "no HTML report (--no-coverage-html)"
                                                                              : (out + "/coverage_html/index.html").c_str());
        } catch (const InputError &e) {
            std::fprintf(stderr, "hil: coverage: %s\n", e.what());
            write_error_verdict(out, c, std::string("coverage: ") + e.what());
            return kHarnessError;
        }
    }
    if (!c.record) {
        std::printf("run: %.3f s virtual in %.3f s wall (%.1fx real time), not recorded\n", c.duration_s, run.wall_s,
                    c.duration_s / run.wall_s);
        return kPass;
    }
    try {
        const Verdict v = evaluate_bundle(out, c);
        nlohmann::json m;
        std::ifstream(out + "/metrics.json") >> m;
        print_summary(m, v, out, run.wall_s, o.quiet);
        return v.pass ? kPass : kFail;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil: evaluation failed: %s\n", e.what());
        write_error_verdict(out, c, std::string("evaluation failed: ") + e.what());
        return kHarnessError;
    }
}

int cmd_evaluate(const std::string &dir) {
    try {
        const Case c = load_bundle_case(dir, Installation::locate().rigs_dir);
        if (const std::string why = unjudgeable_bundle(dir, c); !why.empty()) {
            std::fprintf(stderr, "hil evaluate: %s: %s; nothing to judge\n", dir.c_str(), why.c_str());
            return kHarnessError;
        }
        const Verdict v = evaluate_bundle(dir, c);
        nlohmann::json m;
        std::ifstream(dir + "/metrics.json") >> m;
        print_summary(m, v, dir, 0, false);
        return v.pass ? kPass : kFail;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil evaluate: %s\n", e.what());
        return kHarnessError;
    }
}

// Fits the rate model to an identification run and compares it with the rig and (7).
int cmd_identify(const std::string &dir, const std::string &validate, bool against_rig) {
    try {
        const Case c = load_bundle_case(dir, Installation::locate().rigs_dir);
        const Identified id = identify_bundle(dir);
        const LinearModelParams rig = model_from_rig(c.rig, kLoopPeriodS);
        const LinearModelParams paper;
        std::printf("identified from %zu periods of %s:\n", id.samples, dir.c_str());
        std::printf("  %-10s %12s %12s %14s %12s\n", "", "identified", "std error", "rig (E2 map)", "paper (7)");
        std::printf("  %-10s %12.6f %12.2e %14.6f %12.6f\n", "b0", id.model.b0, id.std_b0, rig.b0, paper.b0);
        std::printf("  %-10s %12.6f %12.2e %14.6f %12.6f\n", "a1", id.model.a1, id.std_a1, rig.a1, paper.a1);
        std::printf("  %-10s %12.6f %12.2e %14.6f %12.6f\n", "a0", id.model.a0, id.std_a0, rig.a0, paper.a0);
        std::printf("  one-step R^2 %.4f, simulated fit %.1f %%\n", id.r2_one_step, id.fit_simulated_pct);
        std::printf("  as a case key: linear_model: {b0: %.6g, a1: %.6g, a0: %.6g}\n", id.model.b0, id.model.a1, id.model.a0);
        const nlohmann::json j = {
            {"samples", id.samples}, {"period_s", id.model.period_s},
            {"b0", id.model.b0}, {"a1", id.model.a1}, {"a0", id.model.a0},
            {"std", {{"b0", id.std_b0}, {"a1", id.std_a1}, {"a0", id.std_a0}}},
            {"r2_one_step", id.r2_one_step}, {"fit_simulated_pct", id.fit_simulated_pct},
            {"rig_model", {{"b0", rig.b0}, {"a1", rig.a1}, {"a0", rig.a0}}},
        };
        std::ofstream(dir + "/identified.json") << j.dump(2) << "\n";
        std::ofstream(dir + "/identified_params.yaml")
            << std::setprecision(10)  // 1 + a1 + a0 is tiny (E3): keep every digit
            << "# The rate model identified from " << dir << " (hil identify), as firmware parameters:\n"
            << "# a case takes it with `params_file: " << dir << "/identified_params.yaml`.\n"
            << "model_b0: " << id.model.b0 << "\nmodel_a1: " << id.model.a1 << "\nmodel_a0: " << id.model.a0 << "\n";
        std::ofstream(dir + "/identified_fit.svg") << svg_line_panels(
            "Fig. 1: identification from " + c.name, "time from the start of the run [s]",
            {{"Rate (10 Hz zero-phase pre-filtered): measured and simulated by the identified model", "rad/s",
              {{"measured", "#4477aa", id.t_s, id.measured_yd}, {"identified model, driven by u alone", "#ee7733", id.t_s, id.predicted_yd, true}}},
             {"Excitation u", "normalised", {{"u", "#228833", id.t_s, id.u}}}});
        if (!validate.empty()) {
            const double fit = validation_fit_pct(validate, id.model);
            std::printf("  validation on %s: simulated fit %.1f %%\n", validate.c_str(), fit);
        }
        if (!against_rig) return kPass;
        const bool ok = std::fabs(id.model.b0 - rig.b0) <= 0.10 * std::fabs(rig.b0) &&
                        std::fabs(id.model.a1 - rig.a1) <= 0.005 && std::fabs(id.model.a0 - rig.a0) <= 0.005;
        std::printf("against the rig: %s\n", ok ? "PASS" : "FAIL (b0 within 10 %, a1 and a0 within 0.005)");
        return ok ? kPass : kFail;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil identify: %s\n", e.what());
        return kHarnessError;
    }
}

// Fig. 5/6: Gamma(e) = 1 - 1/(1 + exp(beta (gamma - |e|))) for several gamma and beta.
int cmd_gamma_plot(const std::string &svg) {
    const auto curve = [](double gamma, double beta, const char *color, const std::string &name) {
        Series s{name, color, {}, {}};
        for (int i = 0; i <= 400; ++i) {
            const double e = -1.5 + 3.0 * i / 400.0;
            s.x.push_back(e);
            s.y.push_back(1.0 - 1.0 / (1.0 + std::exp(beta * (gamma - std::fabs(e)))));
        }
        return s;
    };
    const double pi = 3.14159265358979;
    const std::vector<Panel> panels = {
        {"Fig. 5: beta = 35, gamma varies", "Gamma(e)",
         {curve(pi / 8, 35, "#4477aa", "gamma pi/8"), curve(pi / 4, 35, "#ee7733", "gamma pi/4 (printed)"),
          curve(pi / 3, 35, "#228833", "gamma pi/3")}},
        {"Fig. 6: gamma = pi/4, beta varies", "Gamma(e)",
         {curve(pi / 4, 5, "#4477aa", "beta 5"), curve(pi / 4, 15, "#ee7733", "beta 15"),
          curve(pi / 4, 35, "#228833", "beta 35 (printed)")}},
    };
    if (const fs::path parent = fs::path(svg).parent_path(); !parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
    }
    std::ofstream out(svg);
    out << svg_line_panels("CNF switching function (10)", "e = r - y [rad]", panels);
    if (!out) { std::fprintf(stderr, "hil gamma-plot: cannot write %s\n", svg.c_str()); return kHarnessError; }
    std::printf("wrote %s\n", svg.c_str());
    return kPass;
}

// The pins as a VCD and the timing as a Perfetto trace, from a recorded bundle.
int cmd_export(const std::string &dir) {
    try {
        const ExportCounts n = export_bundle(dir);
        std::printf("wrote %s/pins.vcd (%zu value changes) and %s/timing.perfetto.json (%zu events)\n", dir.c_str(),
                    n.vcd_changes, dir.c_str(), n.trace_events);
        return kPass;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil export: %s\n", e.what());
        return kHarnessError;
    }
}

// One HTML page over several bundles.
struct ReportOptions {
    std::string out = "out/report.html", title = "hilbench report";
    std::vector<std::string> bundles, attachments;
};

int cmd_report(const ReportOptions &o) {
    const std::string &out = o.out;
    try {
        if (const fs::path parent = fs::path(out).parent_path(); !parent.empty()) fs::create_directories(parent);
        write_multi_report(o.bundles, o.title, out, o.attachments);
        std::printf("wrote %s (%zu runs)\n", out.c_str(), o.bundles.size());
        return kPass;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil report: %s\n", e.what());
        return kHarnessError;
    }
}

// The fault types a case may insert, from the case loader's own table.
int cmd_faults() {
    std::printf("fault types (case key faults: [{type, target, start_s, end_s, value}]):\n");
    for (const FaultType &f : fault_types()) {
        std::printf("  %-17s %s\n  %-17s   target: %s", f.name, f.meaning, "", f.targets);
        if (f.value_unit) std::printf("; value [%s] in [%g, %g]", f.value_unit, f.value_min, f.value_max);
        std::printf("\n");
    }
    return kPass;
}

int cmd_boards() {
    try {
        for (const Board &b : list_boards(default_boards_dir())) {
            std::printf("%s  (%s)\n  %s\n", b.name.c_str(), b.file.c_str(), b.description.c_str());
            if (b.crystal_hz) std::printf("  crystal: %g MHz\n", static_cast<double>(b.crystal_hz) * 1e-6);
            else std::printf("  crystal: none\n");
            for (const EscWiring &e : b.escs)
                std::printf("  motor %u ESC: TIM%u CH%u on %s (AF%u), %s\n", e.motor, e.timer, e.channel, e.pin.name().c_str(), e.pin.af,
                            e.protocol.c_str());
            for (const SensorWiring &s : b.sensors) {
                std::printf("  %-5s %s on %s", s.role.c_str(), s.chip.c_str(), s.bus.c_str());
                if (s.cs.wired()) std::printf(", CS %s", s.cs.name().c_str());
                else std::printf(" at 0x%02X", s.address);
                if (s.data_ready.wired()) std::printf(", data ready on %s", s.data_ready.name().c_str());
                std::printf("\n");
            }
            for (const BusWiring &w : b.buses) {
                if (w.scl.wired()) std::printf("  %s: SCL %s, SDA %s\n", w.bus.c_str(), w.scl.name().c_str(), w.sda.name().c_str());
                else std::printf("  %s: SCK %s, MISO %s, MOSI %s\n", w.bus.c_str(), w.sck.name().c_str(), w.miso.name().c_str(), w.mosi.name().c_str());
            }
            if (b.link.usart)
                std::printf("  link: USART%u TX %s, RX %s, %.0f baud\n", b.link.usart, b.link.tx.name().c_str(), b.link.rx.name().c_str(), b.link.baud);
            if (b.console.usart && b.console.usart != b.link.usart)
                std::printf("  console: USART%u TX %s\n", b.console.usart, b.console.tx.name().c_str());
            for (const auto &[what, pins] : {std::pair{"led", &b.leds}, std::pair{"button", &b.buttons}, std::pair{"debug", &b.debug}})
                for (const NamedPin &p : *pins) std::printf("  %s %s on %s%s\n", what, p.name.c_str(), p.pin.name().c_str(), p.active_high ? "" : " (active low)");
            for (const AnalogInput &a : b.analog) {
                std::printf("  analog %s on %s", a.name.c_str(), a.pin.name().c_str());
                if (a.source == AnalogInput::Source::battery) std::printf(": the battery x %g\n", a.gain);
                else if (a.source == AnalogInput::Source::fixed) std::printf(": %g V\n", a.volts);
                else std::printf(": floating\n");
            }
        }
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil boards: %s\n", e.what());
        return kHarnessError;
    }
    return kPass;
}

int cmd_board_header(const std::string &board, const std::string &out) {
    try {
        const std::string dir = default_boards_dir();
        const std::string text = board_header(load_named_board(board, dir));
        if (out.empty()) { std::fputs(text.c_str(), stdout); return kPass; }
        std::ifstream old(out);
        std::stringstream was;
        was << old.rdbuf();
        if (was.str() == text) return kPass;  // unchanged: the firmware is not rebuilt
        std::ofstream o(out);
        o << text;
        if (!o) throw InputError(out + ": cannot write");
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil board-header: %s\n", e.what());
        return kHarnessError;
    }
    return kPass;
}

// run, the commands over one bundle, and those that print what the bench knows.
void add_commands(CLI::App &hil, Action &chosen) {
    auto run = std::make_shared<RunOptions>();
    CLI::App *cmd = add_command(hil, "run", "run one case on the emulated rig, write its bundle and judge it", kRunDetails);
    add_case(*cmd, run->case_path);
    add_out(*cmd, run->out, "DIR", "bundle folder (default out/<case name>; created; existing files are replaced)");
    cmd->add_option("--image", run->image_override, "ELF, Intel HEX or raw binary to run instead of the case's image")->type_name("FILE");
    cmd->add_flag("--quiet", run->quiet, "print only the verdict line");
    cmd->add_flag("--null-plant", run->null_plant, "benchmark baseline: no rig dynamics (sensors at rest)");
    cmd->add_flag("--no-record", run->no_record, "benchmark baseline: write no trace or event log (no verdict)");
    cmd->add_flag("--coverage", run->coverage,
                  "record which instructions and branches of the image ran (a QEMU TCG plugin;\n"
                  "the run is unchanged): coverage.info (lcov), coverage.json, coverage_html/,\n"
                  "profile.folded and profile.svg in the bundle; needs the ELF");
    cmd->add_option("--profile-function", run->profile_function,
                    "with coverage (implied): profile the worst activation of this function apart\n"
                    "(the one with the most instructions, its callees and interrupts included):\n"
                    "profile_worst.folded and profile_worst.svg. FROM..TO: from each entry of FROM\n"
                    "to the next entry of TO (the flight firmware's period: begin_period..end_period)")
        ->type_name("NAME|FROM..TO")
        ->check([](const std::string &v) { return v.empty() ? std::string("an empty name") : std::string(); });
    add_fast_forward(*cmd, run->fast_forward);
    cmd->add_flag("--no-coverage-html", run->no_coverage_html,
                  "with coverage, no genhtml report (suite and gate make one merged report)");
    cmd->add_option("--instruction-ns", run->instruction_ns, "cost of one guest instruction: 32 (nominal 48 MHz), 64, 128, 256")
        ->type_name("N")
        ->check(integer_one_of({kInstructionNs.begin(), kInstructionNs.end()}));
    const CLI::Validator firmware_param(
        [](std::string &text) {
            std::string name;
            double value = 0;
            return parse_param(text, name, value);
        },
        "", "firmware_param");
    cmd->add_option("--param", run->params, "set a firmware parameter (overrides the case's params); repeatable")
        ->type_name("NAME=VALUE")
        ->allow_extra_args(false)
        ->check(firmware_param);
    cmd->add_option("--gdb", run->gdb_port,
                    "QEMU waits for gdb-multiarch on 127.0.0.1:PORT before the first\n"
                    "instruction (target remote 127.0.0.1:PORT); no wall-time limit")
        ->type_name("PORT")
        ->check(integer_in(1024, 65535));
    add_board(*cmd, run->case_options.board_override,
              "run on this board (boards/NAME.yaml or a board file) whatever the\ncase names; its copy goes into the bundle as board.yaml");
    cmd->add_option("--instance", run->instance,
                    "a matrix case's instance K (0 <= K < its number of instances): its\n"
                    "YAML is the bundle's case.yaml, its values instance.json")
        ->type_name("K")
        ->check(integer_in(0, static_cast<long>(kMaxMatrixInstances) - 1));
    cmd->add_flag("--allow-outside-paths", run->case_options.allow_outside_paths,
                  "let the case name files (image, params_file) outside its own\n"
                  "tree (the Git work tree holding it); for a case you trust");
    when_chosen(cmd, chosen, [run] { return cmd_run(*run); });

    add_suite_commands(hil, chosen);
    add_tune_command(hil, chosen);

    auto report = std::make_shared<ReportOptions>();
    cmd = add_command(hil, "report", "one page over several runs: responses overlaid, fault windows, latency, metrics",
                      "One self-contained page: the runs' responses overlaid (angle against the reference,\n"
                      "command, ESC pulse, disturbance; fault windows shaded), a latency histogram per run,\n"
                      "their metrics side by side, then each attachment (.svg inline, other files as text).");
    cmd->add_option("BUNDLE_DIR", report->bundles, "the runs' bundle folders")->required();
    add_out(*cmd, report->out, "FILE.html", "the page (default out/report.html)");
    cmd->add_option("--title", report->title, "the page's title (default: hilbench report)")->type_name("TEXT");
    cmd->add_option("--attach", report->attachments, "append FILE to the page; repeatable")->type_name("FILE")->allow_extra_args(false);
    when_chosen(cmd, chosen, [report] { return cmd_report(*report); });

    // One bundle folder: export, identify, evaluate.
    auto bundle = std::make_shared<std::string>();
    const auto add_bundle_command = [&](const char *name, const char *summary, const char *details) {
        CLI::App *c = add_command(hil, name, summary, details);
        c->add_option("BUNDLE_DIR", *bundle, "a run's bundle folder")->required();
        return c;
    };
    cmd = add_bundle_command("export", "the pins as a VCD (GTKWave, sigrok), the timing as a Perfetto trace",
                             "Writes BUNDLE_DIR/pins.vcd (ESC PWM pins, the link's TX, sensor I2C lines, NVIC lines;\n"
                             "GTKWave, sigrok) and BUNDLE_DIR/timing.perfetto.json (control periods, I2C, link, IRQs,\n"
                             "faults; ui.perfetto.dev or chrome://tracing).");
    when_chosen(cmd, chosen, [bundle] { return cmd_export(*bundle); });

    auto schema_boards = std::make_shared<bool>(false);
    cmd = add_command(hil, "schema", "the case file schema as Markdown (docs/CASES.md is its output)");
    cmd->add_flag("--boards", *schema_boards, "the board file schema instead (docs/BOARDS.md)");
    when_chosen(cmd, chosen, [schema_boards] {
        std::fputs(*schema_boards ? board_schema_markdown().c_str() : case_schema_markdown().c_str(), stdout);
        return kPass;
    });

    cmd = add_command(hil, "boards", "list the boards (boards/*.yaml, or $HIL_BOARDS_DIR): what each wires where");
    when_chosen(cmd, chosen, cmd_boards);

    auto header = std::make_shared<std::pair<std::string, std::string>>();
    cmd = add_command(hil, "board-header", "the flight firmware's board_config.hpp for a board (a name or a board file)");
    cmd->add_option("BOARD", header->first, "a name in boards/ or a board file")->required();
    add_out(*cmd, header->second, "FILE", "write FILE, only if its text changes (default: standard output)");
    when_chosen(cmd, chosen, [header] { return cmd_board_header(header->first, header->second); });

    cmd = add_command(hil, "faults", "list the fault types a case can insert, their targets and values");
    when_chosen(cmd, chosen, cmd_faults);

    auto validate = std::make_shared<std::string>();
    auto against_rig = std::make_shared<bool>(false);
    cmd = add_bundle_command("identify", "fit the rate model of (7) to a run in mode identify (least squares)",
                             "Least-squares fit of yd(k) = -a1 yd(k-1) - a0 yd(k-2) + b0 u(k-2), after the paper's\n"
                             "10 Hz zero-phase pre-filter, from a run in mode identify; writes BUNDLE_DIR/identified.json\n"
                             "and BUNDLE_DIR/identified_params.yaml (a params file a case loads with params_file:,\n"
                             "which the bench sends to the firmware over the link).");
    cmd->add_option("--validate", *validate, "the identified model's simulated fit on another identify run")->type_name("OTHER_BUNDLE");
    cmd->add_flag("--against-rig", *against_rig,
                  "exit 1 unless b0 is within 10 % and a1, a0 within 0.005 of the model\nthe case's rig parameters imply");
    when_chosen(cmd, chosen, [bundle, validate, against_rig] { return cmd_identify(*bundle, *validate, *against_rig); });

    auto svg = std::make_shared<std::string>();
    cmd = add_command(hil, "gamma-plot", "Fig. 5/6: the CNF switching function Gamma(e) of (10) for several gamma and beta");
    cmd->add_option("OUT.svg", *svg, "the plot to write")->required();
    when_chosen(cmd, chosen, [svg] { return cmd_gamma_plot(*svg); });

    cmd = add_bundle_command("evaluate", "re-judge a stored bundle against the case copy inside it (no emulator)",
                             "Re-judges a stored bundle (uses BUNDLE_DIR/case.yaml); a bundle whose run did not\n"
                             "complete (a harness error, the wall-time limit, a killed run) is refused with exit 2.");
    when_chosen(cmd, chosen, [bundle] { return cmd_evaluate(*bundle); });
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App hil{kSummary, "hil"};
    set_up_hil(hil, kVersion, kExitStatus);
    Action chosen;
    add_commands(hil, chosen);
    add_help_command(hil, chosen);
    try {
        return run_command_line(hil, chosen, argc, argv);
    } catch (const std::exception &e) {  // a fault of hil's own, never a crash: say it and exit 2
        std::fprintf(stderr, "hil: internal error: %s\n", e.what());
        return kHarnessError;
    }
}
