// SPDX-License-Identifier: MIT
// hil_bench: speed of the bench, as ratios measured in one run on one machine.
//   (a) the headline case on the full bench (rig, recording, evaluation)
//   (b) the same image and case with a null plant and no recording
// Prints min/median/max wall time, real-time factor (virtual s per wall s),
// bus accesses and bridge timer callbacks per virtual second, and (a)/(b).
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
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Sample {
    double wall_s;
    double virtual_s;
    double accesses, callbacks;
    long max_rss_kib;
};

Sample run_once(const std::vector<std::string> &args, const std::string &bundle) {
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char *> argv;
        for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        if (!std::freopen("/dev/null", "w", stdout)) _exit(126);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!WIFEXITED(status) || WEXITSTATUS(status) > 1) {
        std::fprintf(stderr, "hil_bench: run failed (status %d): %s ...\n", status, args[0].c_str());
        std::exit(2);
    }
    nlohmann::json st;
    std::ifstream(bundle + "/status.json") >> st;
    // ru_maxrss of the reaped child tree: the largest of hil and its QEMU.
    return {wall, st.value("virtual_s", 0.0), st.value("bus_accesses", 0.0), st.value("timer_callbacks", 0.0), ru.ru_maxrss};
}

struct Stats {
    double min, median, max;
};
Stats stats(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return {v.front(), v[v.size() / 2], v.back()};
}

}  // namespace

int main(int argc, char **argv) {
    const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
    std::string hil = (bin / "hil").string();
    std::string case_file = std::string(HIL_SOURCE_DIR) + "/cases/paper/fig7_cnf.yaml";
    int repeats = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--case" && i + 1 < argc) case_file = argv[++i];
        else {
            std::printf("usage: hil_bench [--repeats N] [--case CASE.yaml]\n"
                        "  runs the case N times on the full bench and N times with a null plant and\n"
                        "  no recording, interleaved, and prints wall time, real-time factor and the ratio\n");
            return a == "--help" ? 0 : 64;
        }
    }
    const std::string out = (fs::temp_directory_path() / ("hil_bench_" + std::to_string(getpid()))).string();
    const std::vector<std::pair<std::string, std::vector<std::string>>> configs = {
        {"full bench", {hil, "run", case_file, "--out", out + "/full", "--quiet"}},
        {"null plant, no recording", {hil, "run", case_file, "--out", out + "/null", "--null-plant", "--no-record"}},
    };
    std::vector<std::vector<Sample>> samples(configs.size());
    for (int r = 0; r < repeats; ++r) {
        for (size_t c = 0; c < configs.size(); ++c) {
            const std::string bundle = configs[c].second[4];
            samples[c].push_back(run_once(configs[c].second, bundle));
        }
        std::fprintf(stderr, "\rhil_bench: repeat %d/%d", r + 1, repeats);
    }
    std::fprintf(stderr, "\n");
    std::printf("case: %s, %d repeats each, interleaved\n", case_file.c_str(), repeats);
    std::printf("%-26s %10s %10s %10s %10s %14s %14s %10s\n", "configuration", "wall min", "median", "max", "RTF med",
                "accesses/vs", "callbacks/vs", "maxRSS MiB");
    std::vector<double> medians;
    for (size_t c = 0; c < configs.size(); ++c) {
        std::vector<double> wall;
        for (const auto &s : samples[c]) wall.push_back(s.wall_s);
        const Stats w = stats(wall);
        const Sample &s0 = samples[c].front();
        long rss = 0;
        for (const auto &s : samples[c]) rss = std::max(rss, s.max_rss_kib);
        std::printf("%-26s %9.3fs %9.3fs %9.3fs %9.1fx %14.0f %14.0f %10.1f\n", configs[c].first.c_str(), w.min, w.median,
                    w.max, s0.virtual_s / w.median, s0.accesses / s0.virtual_s, s0.callbacks / s0.virtual_s, rss / 1024.0);
        medians.push_back(w.median);
    }
    std::printf("ratio full / null plant (median wall): %.3f\n", medians[0] / medians[1]);
    fs::remove_all(out);
    return 0;
}
