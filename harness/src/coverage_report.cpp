// SPDX-License-Identifier: MIT
// What --coverage leaves in a bundle or a gate folder (coverage.hpp): coverage.info,
// coverage.json, the profile as collapsed stacks (profile.folded) and as a self-contained
// flame graph (profile.svg), and the HTML report of Debian's genhtml (coverage_html/).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coverage.hpp"
#include "plot.hpp"         // xml_escape
#include "yaml_reader.hpp"  // InputError

namespace fs = std::filesystem;

namespace hil {
namespace {

std::vector<const CovFunction *> profiled(const Coverage &c) {
    std::vector<const CovFunction *> fns;
    for (const auto &f : c.functions)
        if (f.instructions) fns.push_back(&f);
    std::sort(fns.begin(), fns.end(), [](const CovFunction *a, const CovFunction *b) {
        return a->instructions != b->instructions ? a->instructions > b->instructions : a->symbol < b->symbol;
    });
    return fns;
}

// Instructions per function (self), as collapsed stacks (the "frame;frame count" lines of
// Brendan Gregg's stackcollapse, which flamegraph.pl, speedscope and inferno read). The
// plugin records no call stacks, so each stack is image;function.
std::string folded_profile(const Coverage &c, const std::string &root) {
    std::ostringstream o;
    uint64_t named = 0;
    for (const auto *f : profiled(c)) {
        std::string frame = f->name;
        for (char &ch : frame)
            if (ch == ';' || ch == ' ') ch = '_';
        o << root << ";" << frame << " " << f->instructions << "\n";
        named += f->instructions;
    }
    if (c.instructions > named) o << root << ";[no_symbol] " << (c.instructions - named) << "\n";
    return o.str();
}

// The same as a flame graph in SVG without script: the image across the bottom, its
// functions above it, each as wide as its share of the instructions; a frame's title
// (hover) gives its instructions and their virtual time (icount: instruction_ns each).
std::string flame_svg(const Coverage &c, const std::string &root, unsigned instruction_ns) {
    const double width = 1200, row = 18, base_y = 56;
    const double total = static_cast<double>(std::max<uint64_t>(1, c.instructions));
    const auto ms = [&](uint64_t n) { return static_cast<double>(n) * instruction_ns * 1e-6; };
    std::ostringstream o;
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='monospace' font-size='11'>\n"
                  "<text x='4' y='14'>%s: %llu instructions executed, %.3f ms of virtual time at %u ns each (self time per function; hover a frame)</text>\n"
                  "<g><title>%s: %llu instructions</title><rect x='0' y='%.0f' width='%.0f' height='%.0f' fill='#cc8866'/>"
                  "<text x='4' y='%.0f'>%s</text></g>\n",
                  width, base_y + row + 4, xml_escape(root).c_str(), static_cast<unsigned long long>(c.instructions), ms(c.instructions),
                  instruction_ns, xml_escape(root).c_str(), static_cast<unsigned long long>(c.instructions), base_y, width, row - 1,
                  base_y + 13, xml_escape(root).c_str());
    o << buf;
    double x = 0;
    unsigned k = 0;
    for (const auto *f : profiled(c)) {
        const double w = width * static_cast<double>(f->instructions) / total;
        std::snprintf(buf, sizeof buf,
                      "<g><title>%s: %llu instructions (%.2f %%), %.3f ms</title><rect x='%.2f' y='%.0f' width='%.2f' height='%.0f' "
                      "fill='hsl(%u,80%%,60%%)' stroke='#ffffff' stroke-width='0.3'/>",
                      xml_escape(f->pretty).c_str(), static_cast<unsigned long long>(f->instructions),
                      100.0 * static_cast<double>(f->instructions) / total, ms(f->instructions), x, base_y - row, w, row - 1,
                      (k++ * 47) % 60);
        o << buf;
        if (w > 40) o << "<text x='" << x + 2 << "' y='" << base_y - row + 13 << "'>" << xml_escape(f->name.substr(0, static_cast<size_t>(w / 7))) << "</text>";
        o << "</g>\n";
        x += w;
    }
    o << "</svg>\n";
    return o.str();
}

void write_text(const std::string &path, const std::string &text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw InputError("cannot write " + path);
}

}  // namespace

std::string run_genhtml(const std::string &dir, const std::string &title) {
    // SOURCE_DATE_EPOCH: genhtml dates its pages with it, not with the clock, so the same run
    // gives the same report.
    std::vector<std::string> args = {"genhtml", "--quiet", "--branch-coverage", "--function-coverage", "--demangle-cpp",
                                     "--title", title, "--output-directory", dir + "/coverage_html", dir + "/coverage.info"};
    std::error_code ec;
    fs::remove_all(dir + "/coverage_html", ec);
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s = {"SOURCE_DATE_EPOCH=0", "LC_ALL=C", "PATH=/usr/bin:/bin"};
    std::vector<char *> envp;
    for (auto &e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    const std::string log = dir + "/coverage_html.log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    const int err = posix_spawnp(&pid, "genhtml", &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) return std::string("cannot run genhtml (Debian package lcov): ") + std::strerror(err);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "genhtml failed: see " + log;
    fs::remove(log, ec);
    return "";
}

std::string write_coverage_files(const std::string &dir, const Coverage &c, const std::string &test_name, unsigned instruction_ns,
                                 bool html) {
    write_text(dir + "/coverage.info", lcov_tracefile(c, test_name));
    write_text(dir + "/coverage.json", coverage_json(c).dump(1) + "\n");
    const std::string root = fs::path(c.image.substr(0, c.image.find(' '))).filename().string();
    write_text(dir + "/profile.folded", folded_profile(c, root));
    write_text(dir + "/profile.svg", flame_svg(c, root, instruction_ns));
    return html ? run_genhtml(dir, test_name) : std::string();
}

}  // namespace hil
