// SPDX-License-Identifier: MIT
// hil_bench: speed of the bench, as ratios measured in one run on one machine.
//   (a) the headline case on the full bench (rig, recording, evaluation)
//   (b) the same image and case with a null plant and no recording
//   (c) a polling-heavy HAL-style image (tests/firmware/hal_poll.c) against the
//       interrupt/DMA-driven flight firmware, both with a null plant, no recording
//   (d) the whole suite (hil suite cases/) on 1 job and on every core
//   (e) cost probes (tests/firmware/cost_probe.c): the cost model of one instruction,
//       one MMIO read and one rescheduling write, one guest wake, one model event and one
//       plant step, and its prediction of (b)
//   (f) polling images (tests/firmware/hal_lite.c's HAL idioms): a SysTick HAL_Delay loop,
//       a flag-polling I2C read, and one loop polling a modelled (GPIOC_IDR) and an
//       unmodelled (USB_ISTR) register; with hil's --fast-forward, (c) and the HAL_Delay
//       image again with it off, so one run shows the speed-up
//   --scaling: wall time against virtual length (the case cut to 1, 10 and 100 s) and
//       against the number of cases in a suite (1, 4, 16 copies of a short case on 1 and
//       2 jobs); the generated cases in a temporary folder
// Prints min/median/max wall time, real-time factor (virtual s per wall s), guest
// instructions per wall second, bus (MMIO) accesses, model events (the library's
// timer callbacks: a byte's end, an I2C phase, a timer update) and peripheral IRQ
// raises (guest wakes) per virtual second, peak memory of one emulator instance, the
// share of guest instructions fast-forward skipped (QEMU's HIL_FFWD_STATS line; blank when
// QEMU wrote none), and the ratios.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Sample {
    double wall_s = 0;
    double virtual_s = 0;
    double accesses = 0, writes = 0, instructions = 0, sleeps = 0, events = 0, irqs = 0;
    long max_rss_kib = 0;
    double skipped_share = -1;  // fast-forward's skipped / all guest instructions; -1: not reported
};

// QEMU's HIL_FFWD_STATS file: one line `fast_forward skips=K skipped_instructions=S
// instructions=T`. -1 if absent or not that line.
double skipped_share(const std::string &path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) return -1;
    unsigned long long skips = 0, skipped = 0, total = 0;
    if (std::sscanf(line.c_str(), "fast_forward skips=%llu skipped_instructions=%llu instructions=%llu", &skips, &skipped,
                    &total) != 3 || total == 0 || skipped > total)
        return -1;
    return static_cast<double>(skipped) / static_cast<double>(total);
}

// Runs a command to completion; its wall time and the largest RSS of its process tree.
// ffwd_stats: the file QEMU writes its fast-forward line to ("": none asked).
Sample run_once(const std::vector<std::string> &args, const std::string &bundle, const std::string &ffwd_stats = "") {
    if (!ffwd_stats.empty()) std::remove(ffwd_stats.c_str());
    // The previous run's files written back first, outside the timing: after the suite's
    // hundreds of megabytes, the kernel's writeback otherwise lands on the next run.
    sync();
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char *> argv;
        for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        if (!std::freopen("/dev/null", "w", stdout)) _exit(126);
        if (!ffwd_stats.empty()) setenv("HIL_FFWD_STATS", ffwd_stats.c_str(), 1);  // hil passes it on to QEMU
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    Sample s;
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.max_rss_kib = ru.ru_maxrss;  // of the reaped child tree: the largest of hil and its QEMUs
    if (!WIFEXITED(status) || WEXITSTATUS(status) > 1) {
        std::fprintf(stderr, "hil_bench: run failed (status %d): %s %s ...\n", status, args[0].c_str(),
                     args.size() > 1 ? args[1].c_str() : "");
        std::exit(2);
    }
    if (!ffwd_stats.empty()) s.skipped_share = skipped_share(ffwd_stats);
    if (bundle.empty()) return s;
    nlohmann::json st;
    std::ifstream(bundle + "/status.json") >> st;
    s.virtual_s = st.value("virtual_s", 0.0);
    s.accesses = st.value("bus_accesses", 0.0);
    s.writes = st.value("bus_writes", 0.0);
    s.instructions = st.value("guest_instructions", 0.0);
    s.sleeps = st.value("guest_sleeps", 0.0);
    s.events = st.value("timer_callbacks", 0.0);
    s.irqs = st.value("irq_raises", 0.0);
    return s;
}

struct Stats {
    double min, median, max;
};
Stats stats(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return {v.front(), v[v.size() / 2], v.back()};
}

struct Config {
    std::string name;
    std::vector<std::string> args;
    std::string bundle;  // empty: a suite (no single status.json)
};

// Whether `hil run --help` lists an option (the fast-forward switch lands with QEMU's
// fast-forward; until then its rows are left out, not failed).
bool hil_has_option(const std::string &hil, const std::string &option) {
    FILE *p = popen((hil + " run --help 2>&1").c_str(), "r");
    if (!p) return false;
    std::string text;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
    pclose(p);
    return text.find(option + " ") != std::string::npos || text.find(option + ",") != std::string::npos;
}

std::string read_text(const std::string &path) {
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// A case's text with its top-level `key: value` line replaced (or added).
std::string with_key(const std::string &yaml, const std::string &key, const std::string &value) {
    const std::regex line("^" + key + ":.*$", std::regex::multiline);
    if (std::regex_search(yaml, line)) return std::regex_replace(yaml, line, key + ": " + value);
    return yaml + "\n" + key + ": " + value + "\n";
}

// Runs each configuration `repeats` times, interleaved; the samples per configuration.
std::vector<std::vector<Sample>> measure(const std::vector<Config> &configs, int repeats, const std::string &out) {
    std::vector<std::vector<Sample>> samples(configs.size());
    for (int r = 0; r < repeats; ++r) {
        for (size_t c = 0; c < configs.size(); ++c) {
            std::fprintf(stderr, "\rhil_bench: repeat %d/%d: %-32s", r + 1, repeats, configs[c].name.c_str());
            const std::string stats = configs[c].bundle.empty() ? "" : out + "/ffwd_" + std::to_string(c) + ".txt";
            samples[c].push_back(run_once(configs[c].args, configs[c].bundle, stats));
        }
    }
    std::fprintf(stderr, "\n");
    return samples;
}

// --scaling: wall time against a case's virtual length, and against a suite's size and jobs.
int scaling(const std::string &hil, const std::string &case_file, const std::string &short_case, int repeats,
            const std::string &out) {
    fs::create_directories(out + "/cases");
    const std::string image = fs::path(hil).parent_path().parent_path() / "firmware" / "flight.elf";
    std::vector<Config> configs;
    const std::string text = read_text(case_file);
    for (const int seconds : {1, 10, 100}) {
        const std::string file = out + "/cases/length_" + std::to_string(seconds) + "s.yaml";
        std::string yaml = with_key(with_key(text, "duration_s", std::to_string(seconds)), "name", "length_" + std::to_string(seconds) + "s");
        if (seconds < 2) {  // the headline arms at 1.5 s and steps at 2 s: its first second is disarmed, with no reference
            yaml = with_key(yaml, "arm_at_s", "null");
            yaml = std::regex_replace(yaml, std::regex("^reference:\\n(  - .*\\n)+", std::regex::multiline), "");
        }
        std::ofstream(file) << yaml;
        configs.push_back({"case cut to " + std::to_string(seconds) + " s",
                           {hil, "run", file, "--image", image, "--out", out + "/length" + std::to_string(seconds), "--quiet"},
                           out + "/length" + std::to_string(seconds)});
    }
    const std::string short_text = read_text(short_case);
    for (const int copies : {1, 4, 16}) {
        const std::string dir = out + "/cases/suite" + std::to_string(copies);
        fs::create_directories(dir);
        for (int k = 0; k < copies; ++k)
            std::ofstream(dir + "/copy" + std::to_string(k) + ".yaml") << with_key(short_text, "name", "copy" + std::to_string(k));
        for (const int jobs : {1, 2})
            configs.push_back({"suite of " + std::to_string(copies) + ", " + std::to_string(jobs) + " job" + (jobs > 1 ? "s" : ""),
                               {hil, "suite", dir, "--out", out + "/suite" + std::to_string(copies) + "_" + std::to_string(jobs),
                                "--jobs", std::to_string(jobs)},
                               ""});
    }
    const auto samples = measure(configs, repeats, out);
    std::printf("scaling: %s cut to 1, 10, 100 s; suites of copies of %s; %d repeats each, interleaved\n",
                case_file.c_str(), short_case.c_str(), repeats);
    std::printf("%-28s %8s %8s %8s %12s\n", "configuration", "wall min", "median", "max", "per unit");
    for (size_t c = 0; c < configs.size(); ++c) {
        std::vector<double> wall;
        for (const auto &x : samples[c]) wall.push_back(x.wall_s);
        const Stats w = stats(wall);
        // Per virtual second for a case, per case for a suite.
        const double units = c < 3 ? samples[c].front().virtual_s : static_cast<double>(std::vector<int>{1, 4, 16}[(c - 3) / 2]);
        std::printf("%-28s %7.3fs %7.3fs %7.3fs %9.4f s/%s\n", configs[c].name.c_str(), w.min, w.median, w.max,
                    w.median / std::max(units, 1e-9), c < 3 ? "vs" : "case");
    }
    fs::remove_all(out);
    return 0;
}

}  // namespace

int main(int argc, char **argv) {
    const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
    const std::string hil = (bin / "hil").string();
    const std::string src = HIL_SOURCE_DIR;
    std::string case_file = src + "/cases/paper/fig7_cnf.yaml";
    std::string hal_image = (bin.parent_path() / "test-images" / "hal_poll.elf").string();
    int repeats = 5;
    bool suite = true, scale = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--case" && i + 1 < argc) case_file = argv[++i];
        else if (a == "--no-suite") suite = false;
        else if (a == "--scaling") scale = true;
        else {
            std::printf("usage: hil_bench [--repeats N] [--case CASE.yaml] [--no-suite] [--scaling]\n"
                        "  (a) the case on the full bench, (b) with a null plant and no recording, (a') with the\n"
                        "  rig but no recording,\n"
                        "  (c) the polling-heavy HAL-style image and the flight firmware, (d) hil suite cases/\n"
                        "  on 1 job and on every core, (e) cost probes (start-up, instruction, MMIO read and write, wake,\n"
                        "  model event) and the cost model they give, (f) polling images (HAL_Delay, I2C flags, a\n"
                        "  modelled and an unmodelled register; with --fast-forward off too); N runs each,\n"
                        "  interleaved (the suite runs N times too)\n"
                        "  --scaling: instead, wall time of the case cut to 1, 10 and 100 s of virtual time, and of\n"
                        "  suites of 1, 4 and 16 copies of a short case on 1 and 2 jobs\n");
            return a == "--help" ? 0 : 64;
        }
    }
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::string out = (fs::temp_directory_path() / ("hil_bench_" + std::to_string(getpid()))).string();
    if (scale) return scaling(hil, case_file, src + "/tests/cases/short_step.yaml", repeats, out);
    std::vector<Config> configs = {
        {"(a) full bench", {hil, "run", case_file, "--out", out + "/full", "--quiet"}, out + "/full"},
        {"(b) null plant, no record", {hil, "run", case_file, "--out", out + "/null", "--null-plant", "--no-record"}, out + "/null"},
        {"(c) HAL polling image", {hil, "run", src + "/tests/emulator/hal_poll.yaml", "--image", hal_image, "--out", out + "/hal",
                                   "--null-plant", "--no-record"}, out + "/hal"},
        // (a) less (b), split: the rig's dynamics alone, then the recording and the verdict
        {"(a') rig, no record", {hil, "run", case_file, "--out", out + "/rig", "--no-record"}, out + "/rig"},
    };
    const std::string images = (bin.parent_path() / "test-images").string();
    const auto probe = [&](const char *name, const std::string &yaml, const char *image, const char *dir) {
        return Config{name, {hil, "run", src + "/bench/cases/" + yaml, "--image", images + "/" + image, "--out", out + dir,
                             "--null-plant", "--no-record"}, out + dir};
    };
    // (f) polling images, each 2 s of virtual time; the fast-forward pairs only once hil has the switch.
    const auto polling = [&](const std::string &name, const std::string &image, const std::string &dir, bool ffwd_off) {
        Config c{name, {hil, "run", src + "/tests/emulator/" + image + ".yaml", "--image", images + "/" + image + ".elf", "--out",
                        out + dir, "--null-plant", "--no-record"}, out + dir};
        if (ffwd_off) c.args.insert(c.args.end(), {"--fast-forward", "off"});
        return c;
    };
    const bool ffwd_switch = hil_has_option(hil, "--fast-forward");
    if (ffwd_switch) configs.push_back(polling("(c) HAL polling, ffwd off", "hal_poll", "/hal_off", true));
    configs.push_back(polling("(f) HAL_Delay on SysTick", "hal_delay", "/delay", false));
    if (ffwd_switch) configs.push_back(polling("(f) HAL_Delay, ffwd off", "hal_delay", "/delay_off", true));
    configs.push_back(polling("(f) I2C flag polling", "i2c_poll", "/i2c", false));
    if (ffwd_switch) configs.push_back(polling("(f) I2C flag polling, ffwd off", "i2c_poll", "/i2c_off", true));
    configs.push_back(polling("(f) poll GPIOC_IDR (modelled)", "poll_idle_gpio", "/gpio", false));
    configs.push_back(polling("(f) poll USB_ISTR (unmodelled)", "poll_idle_usb", "/usb", false));
    const size_t first_probe = configs.size();
    configs.push_back(probe("(e) start-up (10 ms ALU)", "cost_startup.yaml", "cost_probe1.elf", "/p0"));
    configs.push_back(probe("(e) ALU loop", "cost_probe.yaml", "cost_probe1.elf", "/p1"));
    configs.push_back(probe("(e) MMIO loop", "cost_probe.yaml", "cost_probe2.elf", "/p2"));
    configs.push_back(probe("(e) WFI, 20 kHz SysTick", "cost_probe.yaml", "cost_probe3.elf", "/p3"));
    configs.push_back(probe("(e) DMA bytes, core asleep", "cost_probe.yaml", "cost_probe4.elf", "/p4"));
    configs.push_back(probe("(e) MMIO writes, TIM3 CCR1", "cost_probe.yaml", "cost_probe5.elf", "/p5"));
    const size_t first_suite = configs.size();
    if (suite) {
        configs.push_back({"(d) suite, 1 job", {hil, "suite", src + "/cases", "--out", out + "/suite1", "--jobs", "1"}, ""});
        configs.push_back({"(d) suite, " + std::to_string(cores) + " jobs",
                           {hil, "suite", src + "/cases", "--out", out + "/suiteN", "--jobs", std::to_string(cores)}, ""});
    }
    const std::vector<std::vector<Sample>> samples = measure(configs, repeats, out);
    std::printf("case: %s; %d repeats each, interleaved; %u cores%s\n", case_file.c_str(), repeats, cores,
                ffwd_switch ? "" : "; hil has no --fast-forward yet: no rows with it off");
    std::printf("%-30s %8s %8s %8s %8s %9s %9s %9s %9s %8s %7s\n", "configuration", "wall min", "median", "max", "RTF med",
                "Minsn/s", "MMIO/vs", "events/vs", "IRQs/vs", "RSS MiB", "ffwd %");
    std::vector<double> medians, minima;
    long peak_rss = 0;
    for (size_t c = 0; c < configs.size(); ++c) {
        std::vector<double> wall;
        long rss = 0;
        for (const auto &s : samples[c]) {
            wall.push_back(s.wall_s);
            rss = std::max(rss, s.max_rss_kib);
        }
        const Stats w = stats(wall);
        medians.push_back(w.median);
        minima.push_back(w.min);
        peak_rss = std::max(peak_rss, rss);
        const Sample &s0 = samples[c].front();
        if (configs[c].bundle.empty()) {
            std::printf("%-30s %7.3fs %7.3fs %7.3fs %8s %9s %9s %9s %9s %8.1f\n", configs[c].name.c_str(), w.min, w.median,
                        w.max, "-", "-", "-", "-", "-", rss / 1024.0);
            continue;
        }
        const double vs = s0.virtual_s > 0 ? s0.virtual_s : 1;
        char skipped[16] = "";  // blank: QEMU reported no fast-forward
        if (s0.skipped_share >= 0) std::snprintf(skipped, sizeof skipped, "%.1f", 100 * s0.skipped_share);
        std::printf("%-30s %7.3fs %7.3fs %7.3fs %7.1fx %9.1f %9.0f %9.0f %9.0f %8.1f %7s\n", configs[c].name.c_str(), w.min,
                    w.median, w.max, s0.virtual_s / w.median, s0.instructions / w.median / 1e6, s0.accesses / vs,
                    s0.events / vs, s0.irqs / vs, rss / 1024.0, skipped);
    }
    // Fast-forward's speed-up, each image against itself with the switch off, and polling an
    // unmodelled register against polling a modelled one (issue 18 item 4); from the fastest
    // repeats, as the targets below.
    const auto row = [&](const std::string &name) {
        for (size_t c = 0; c < configs.size(); ++c)
            if (configs[c].name == name) return c;
        return configs.size();
    };
    const auto wall_ratio = [&](const std::string &slow, const std::string &fast) {
        const size_t a = row(slow), b = row(fast);
        return a < configs.size() && b < configs.size() ? minima[a] / minima[b] : -1.0;
    };
    struct Speedup { const char *what, *off, *on; double target; };
    const Speedup speedups[] = {
        {"HAL polling image", "(c) HAL polling, ffwd off", "(c) HAL polling image", 4},
        {"HAL_Delay image", "(f) HAL_Delay, ffwd off", "(f) HAL_Delay on SysTick", 10},
        {"I2C flag polling image", "(f) I2C flag polling, ffwd off", "(f) I2C flag polling", 10},
    };
    const double rtf_hal = samples[2].front().virtual_s / medians[2], rtf_flight = samples[1].front().virtual_s / medians[1];
    std::printf("ratio RTF (b) flight firmware / (c) HAL polling image: %.2f\n", rtf_flight / rtf_hal);
    if (suite) std::printf("suite speed-up, %u jobs over 1 job: %.2fx\n", cores, medians[first_suite] / medians[first_suite + 1]);

    // Issue 7's targets. Judged on the fastest of the repeats: on a shared machine the
    // others carry other tenants' load (medians alongside).
    const auto verdict = [](bool met) { return met ? "met" : "NOT met"; };
    const double rtf_a = samples[0].front().virtual_s / minima[0], rtf_a_med = samples[0].front().virtual_s / medians[0];
    const double ratio = minima[0] / minima[1], ratio_med = medians[0] / medians[1];
    const double rtf_hal_best = samples[2].front().virtual_s / minima[2];
    std::printf("targets (fastest repeat; median in brackets):\n");
    std::printf("  headline >= 150x real time         %7.1fx (%.1fx)   %s\n", rtf_a, rtf_a_med, verdict(rtf_a >= 150));
    std::printf("  (a)/(b) <= 1.3                     %7.3f  (%.3f)   %s\n", ratio, ratio_med, verdict(ratio <= 1.3));
    std::printf("  HAL polling image >= 20x           %7.1fx (%.1fx)   %s\n", rtf_hal_best, rtf_hal, verdict(rtf_hal_best >= 20));
    if (suite) {
        const double speedup = minima[first_suite] / minima[first_suite + 1];
        std::printf("  suite scales with cores (>= 0.8 x %u) %5.2fx (%.2fx)   %s\n", cores, speedup,
                    medians[first_suite] / medians[first_suite + 1], verdict(speedup >= 0.8 * cores));
    }
    std::printf("  memory per instance < 100 MiB      %7.1f MiB          %s\n", peak_rss / 1024.0,
                verdict(peak_rss < 100 * 1024));
    // Issue 18's: fast-forward's speed-up as wall with it off over wall with it on, whole and
    // beyond the fixed start-up (QEMU, the library, the evaluation: probe (e)'s 10 ms run).
    const double t_fixed = minima[first_probe];
    for (const auto &sp : speedups) {
        const double x = wall_ratio(sp.off, sp.on);
        if (x < 0) {
            std::printf("  %-22s fast-forward >= %2.0fx   (no --fast-forward switch: not measured)\n", sp.what, sp.target);
            continue;
        }
        const double off = minima[row(sp.off)], on = minima[row(sp.on)];
        const double beyond = on > t_fixed ? (off - t_fixed) / (on - t_fixed) : 0;
        std::printf("  %-22s fast-forward >= %2.0fx %6.2fx (%.1fx beyond the %.0f ms start-up)   %s\n", sp.what, sp.target, x,
                    beyond, t_fixed * 1e3, verdict(x >= sp.target));
    }
    const double unmodelled = wall_ratio("(f) poll USB_ISTR (unmodelled)", "(f) poll GPIOC_IDR (modelled)");
    std::printf("  unmodelled register polled no slower %6.3f (wall USB_ISTR / GPIOC_IDR)  %s\n", unmodelled,
                verdict(unmodelled <= 1));

    // Cost model: wall = start-up + instructions c_insn + MMIO reads c_mmio + writes c_write + IRQ wakes c_wake
    // + model events c_event (+ plant steps c_step and recording on the full bench). From the
    // fastest repeats, as the targets: the others carry other tenants' load.
    const Sample &p0 = samples[first_probe].front();
    const double t_start = minima[first_probe];
    double c_insn = 0;
    // Probe k's wall beyond start-up and its instructions, per unit of what it exercises.
    const auto cost_per = [&](size_t k, double Sample::*what) {
        const Sample &p = samples[first_probe + k].front();
        return (minima[first_probe + k] - t_start - (p.instructions - p0.instructions) * c_insn) /
               std::max(1.0, p.*what - p0.*what);
    };
    c_insn = cost_per(1, &Sample::instructions);  // the ALU loop: nothing but instructions
    const double c_mmio = cost_per(2, &Sample::accesses);
    // A write that moves a timer compare: the model reschedules, the bridge re-arms its timer.
    const double c_write = cost_per(5, &Sample::accesses);
    // Probe 3's wakes come from SysTick (inside QEMU's NVIC): one per vCPU-loop warp.
    const double c_wake = cost_per(3, &Sample::sleeps);
    const double c_event = cost_per(4, &Sample::events);
    const Sample &a = samples[0].front(), &b = samples[1].front();
    const double steps = a.virtual_s / 1e-3;  // the plant's 1 ms steps
    const double c_step = (minima[3] - minima[1]) / steps;
    const double t_record = minima[0] - minima[3];
    const double parts_b[] = {t_start, b.instructions * c_insn, (b.accesses - b.writes) * c_mmio + b.writes * c_write,
                              b.irqs * c_wake, b.events * c_event};
    double predicted_b = 0;
    for (double part : parts_b) predicted_b += part;
    std::printf("cost model (from the probes' fastest repeats):\n"
                "  fixed start-up and evaluation  %8.1f ms\n"
                "  one guest instruction          %8.2f ns\n"
                "  one MMIO access (bridge+model) %8.0f ns   (a status read; %.0f ns a write that reschedules)\n"
                "  one guest wake (WFI -> IRQ)    %8.2f us\n"
                "  one model event, core asleep   %8.2f us   (a byte's end, an I2C phase: the DMA probe)\n"
                "  one plant step (Bullet)        %8.2f us   (from (a') - (b))\n"
                "  recording and evaluation       %8.1f ms   (from (a) - (a'): trace, event log, UART log, verdict, plots)\n",
                t_start * 1e3, c_insn * 1e9, c_mmio * 1e9, c_write * 1e9, c_wake * 1e6, c_event * 1e6, c_step * 1e6, t_record * 1e3);
    std::printf("  (b) predicted %.3f s = %.0f ms start + %.0f ms instructions + %.0f ms MMIO + %.0f ms IRQ wakes"
                " + %.0f ms model events; fastest measured %.3f s\n",
                predicted_b, parts_b[0] * 1e3, parts_b[1] * 1e3, parts_b[2] * 1e3, parts_b[3] * 1e3, parts_b[4] * 1e3, minima[1]);
    // Issue 18 item 1: the headline's floor is what its guest alone costs (start-up, its
    // instructions, its wakes), from this run's probes; the full bench should be within 1.5x.
    const double floor_a = t_start + a.instructions * c_insn + a.irqs * c_wake;
    std::printf("  (a) floor %.3f s = %.0f ms start + %.0f ms instructions + %.0f ms IRQ wakes; full bench %.3f s = %.2fx the"
                " floor (target <= 1.5: %s)\n",
                floor_a, t_start * 1e3, a.instructions * c_insn * 1e3, a.irqs * c_wake * 1e3, minima[0], minima[0] / floor_a,
                verdict(minima[0] <= 1.5 * floor_a));
    fs::remove_all(out);
    return 0;
}
