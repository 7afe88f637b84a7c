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
#include <map>
#include <sstream>

#include "coverage.hpp"
#include "plot.hpp"         // xml_escape
#include "yaml_reader.hpp"  // InputError

namespace fs = std::filesystem;

namespace hil {
namespace {

// A frame's name as collapsed stacks may hold it: no ';' (the separator), no ' ' (before the count).
std::string frame_text(std::string f) {
    for (char &ch : f)
        if (ch == ';' || ch == ' ') ch = '_';
    return f;
}

// The call paths' instructions (all, or those of the worst focus activation) as collapsed
// stacks: "image;Reset_Handler;main;run_period;I2cMaster::read 1234" lines, the format of
// Brendan Gregg's stackcollapse that flamegraph.pl, speedscope and inferno read.
std::string folded_profile(const Coverage &c, const std::string &root, bool worst) {
    std::ostringstream o;
    for (const auto &p : c.call_paths) {
        const uint64_t n = worst ? p.worst_instructions : p.instructions;
        if (!n) continue;
        o << frame_text(root);
        for (const auto &f : p.frames) o << ";" << frame_text(f);
        o << " " << n << "\n";
    }
    return o.str();
}

// The same paths as a tree: each frame's total (itself and what it called).
struct FlameNode {
    std::string name;
    uint64_t total = 0;
    std::map<std::string, FlameNode> children;
};

FlameNode flame_tree(const Coverage &c, const std::string &root, bool worst) {
    FlameNode top{root, 0, {}};
    for (const auto &p : c.call_paths) {
        const uint64_t n = worst ? p.worst_instructions : p.instructions;
        if (!n) continue;
        top.total += n;
        FlameNode *at = &top;
        for (const auto &f : p.frames) {
            FlameNode &next = at->children[f];
            next.name = f;
            next.total += n;
            at = &next;
        }
    }
    return top;
}

unsigned flame_depth(const FlameNode &n) {
    unsigned d = 0;
    for (const auto &[k, ch] : n.children) d = std::max(d, flame_depth(ch));
    return d + 1;
}

// A flame graph in SVG without script: the image across the bottom, each call path's frames
// stacked above it, each frame as wide as its share of the instructions (its callees
// included); a frame's title (hover) gives its instructions and their virtual time at
// instruction_ns each (icount: the guest's time, sleep excluded).
std::string flame_svg(const Coverage &c, const std::string &root, unsigned instruction_ns, bool worst) {
    const FlameNode top = flame_tree(c, root, worst);
    const double width = 1200, row = 18;
    const unsigned rows = flame_depth(top);
    const double base_y = 30 + row * rows;
    const double total = static_cast<double>(std::max<uint64_t>(1, top.total));
    const auto ms = [&](uint64_t n) { return static_cast<double>(n) * instruction_ns * 1e-6; };
    std::ostringstream o;
    char buf[1024];
    const std::string what = worst ? "the worst activation of " + c.focus + " (the most instructions, of " +
                                         std::to_string(c.focus_activations) +
                                         (c.focus_abandoned ? "; " + std::to_string(c.focus_abandoned) + " cut short by a reset, not judged" : "") + ")"
                                   : std::string("the whole run");
    std::snprintf(buf, sizeof buf,
                  "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' font-family='monospace' font-size='11'>\n"
                  "<text x='4' y='14'>%s, %s: %llu instructions, %.3f ms of virtual time at %u ns each (frames with their callees; hover a frame)</text>\n",
                  width, base_y + 4, xml_escape(root).c_str(), xml_escape(what).c_str(), static_cast<unsigned long long>(top.total),
                  ms(top.total), instruction_ns);
    o << buf;
    unsigned k = 0;
    const auto draw = [&](const auto &self, const FlameNode &n, double x, unsigned level) -> void {
        const double w = width * static_cast<double>(n.total) / total;
        if (w < 0.1) return;
        const double y = base_y - row * (level + 1);
        std::snprintf(buf, sizeof buf,
                      "<g><title>%s: %llu instructions (%.2f %%), %.3f ms</title><rect x='%.2f' y='%.0f' width='%.2f' height='%.0f' "
                      "fill='hsl(%u,80%%,60%%)' stroke='#ffffff' stroke-width='0.3'/>",
                      xml_escape(n.name).c_str(), static_cast<unsigned long long>(n.total), 100.0 * static_cast<double>(n.total) / total,
                      ms(n.total), x, y, w, row - 1, level == 0 ? 20u : (k++ * 47) % 60);
        o << buf;
        if (w > 40) o << "<text x='" << x + 2 << "' y='" << y + 13 << "'>" << xml_escape(n.name.substr(0, static_cast<size_t>(w / 7))) << "</text>";
        o << "</g>\n";
        for (const auto &[key, ch] : n.children) {
            self(self, ch, x, level + 1);
            x += width * static_cast<double>(ch.total) / total;
        }
    };
    draw(draw, top, 0, 0);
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
    // SOURCE_DATE_EPOCH: genhtml dates its pages with it, not with the clock; PERL_HASH_SEED=0:
    // its sorted pages break ties (files of equal coverage) in Perl's hash order, random per
    // process otherwise. So the same run gives the same report.
    std::vector<std::string> args = {"genhtml", "--quiet", "--branch-coverage", "--function-coverage", "--demangle-cpp",
                                     "--title", title, "--output-directory", dir + "/coverage_html", dir + "/coverage.info"};
    std::error_code ec;
    fs::remove_all(dir + "/coverage_html", ec);
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s = {"SOURCE_DATE_EPOCH=0", "PERL_HASH_SEED=0", "PERL_PERTURB_KEYS=0", "LC_ALL=C", "PATH=/usr/bin:/bin"};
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
    write_text(dir + "/profile.folded", folded_profile(c, root, false));
    write_text(dir + "/profile.svg", flame_svg(c, root, instruction_ns, false));
    std::error_code ec;
    for (const char *f : {"profile_worst.folded", "profile_worst.svg"}) fs::remove(dir + "/" + f, ec);
    if (!c.focus.empty()) {
        write_text(dir + "/profile_worst.folded", folded_profile(c, root, true));
        write_text(dir + "/profile_worst.svg", flame_svg(c, root, instruction_ns, true));
    }
    return html ? run_genhtml(dir, test_name) : std::string();
}

}  // namespace hil
