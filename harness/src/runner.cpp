// SPDX-License-Identifier: MIT
// Spawns qemu-system-arm -M stm32f072-rig for one case and waits for it with a
// wall-clock watchdog. Nothing here reads the guest's time: QEMU's icount
// clock is the only clock of the run.
#include "runner.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "children.hpp"
#include "coverage.hpp"  // exception_entries
#include "link_protocol.hpp"

namespace hil {
namespace fs = std::filesystem;

Installation Installation::locate() {
    const fs::path exe = fs::read_symlink("/proc/self/exe");
    const fs::path bin = exe.parent_path(), build = bin.parent_path();
    const auto env = [](const char *name, const std::string &dflt) {
        const char *v = std::getenv(name);
        return v && *v ? std::string(v) : dflt;
    };
    Installation i;
    i.qemu = env("HIL_QEMU", (bin / "qemu-system-arm").string());
    i.rig_library = env("HIL_RIG_LIB", (build / "lib" / "libhilrig.so").string());
    i.firmware = env("HIL_FIRMWARE", (build / "firmware" / "flight.elf").string());
    i.rigs_dir = env("HIL_RIGS_DIR", std::string(HIL_SOURCE_DIR) + "/cases/rigs");
    i.coverage_plugin = env("HIL_COVERAGE_PLUGIN", (build / "lib" / "libhil_coverage.so").string());
    return i;
}

namespace {
int64_t ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

TimedBytes frame(double t_s, hlink::MsgType type, const void *payload, uint8_t len, std::string what) {
    uint8_t buf[hlink::kMaxPayload + hlink::kOverhead];
    const unsigned n = hlink::encode(type, payload, len, buf);
    return {ns(t_s), std::vector<uint8_t>(buf, buf + n), std::move(what)};
}
}  // namespace

RunConfig make_run_config(const Case &c, const std::string &bundle_dir) {
    RunConfig r;
    r.bundle_dir = bundle_dir;
    r.duration_s = c.duration_s;
    r.seed = c.seed;
    r.rig = c.rig;
    r.plant = c.plant;
    r.linear = c.linear;
    r.initial_angle_rad = c.initial_angle_rad;
    r.gyro = c.gyro;
    r.imu = c.imu;
    r.board = c.board;
    r.link_baud = c.board.link.baud;
    r.record = c.record;
    r.null_plant = c.null_plant;
    r.max_file_bytes = c.max_file_bytes;
    r.max_bundle_bytes = c.max_bundle_bytes;
    r.wall_timeout_s = c.gdb_port ? 0.0 : c.wall_timeout_s;
    r.parent_pid = static_cast<int64_t>(getpid());
    for (const auto &s : c.reference) r.reference_rad.push_back({s.at_s, s.value_rad});
    for (const auto &d : c.disturbance) r.disturbance_N_m.push_back({d.at_s, d.torque_N_m});
    r.faults = c.faults;
    r.inputs = c.inputs;
    r.trace_pins = c.trace_pins;
    if (!c.link) return r;
    for (const auto &[name, value] : c.params) {
        uint8_t p[5];
        p[0] = static_cast<uint8_t>(hlink::param_spec(name.c_str())->id);  // the case loader checked the name
        const float f = static_cast<float>(value);
        std::memcpy(p + 1, &f, 4);
        r.link_tx.push_back(frame(c.setup_at_s, hlink::MsgType::SetParam, p, 5, "set_param " + name + " " + std::to_string(value)));
    }
    const hlink::Mode mode = c.mode == "pd"         ? hlink::Mode::PD
                             : c.mode == "cnf"      ? hlink::Mode::CNF
                             : c.mode == "identify" ? hlink::Mode::Identify
                                                    : hlink::Mode::MotorsOff;
    const uint8_t m[2] = {static_cast<uint8_t>(mode), static_cast<uint8_t>(c.observer ? 1 : 0)};
    r.link_tx.push_back(frame(c.setup_at_s, hlink::MsgType::SetMode, m, 2, "set_mode " + c.mode + (c.observer ? " + observer" : "")));
    if (c.arm_at_s) {
        const uint8_t a = 1;
        r.link_tx.push_back(frame(*c.arm_at_s, hlink::MsgType::Arm, &a, 1, "arm"));
    }
    if (c.save_params_at_s) r.link_tx.push_back(frame(*c.save_params_at_s, hlink::MsgType::SaveParams, nullptr, 0, "save_params"));
    if (c.read_params_at_s) {
        for (const hlink::ParamSpec &spec : hlink::kParamSpecs) {
            const uint8_t id = static_cast<uint8_t>(spec.id);
            r.link_tx.push_back(frame(*c.read_params_at_s, hlink::MsgType::GetParam, &id, 1, std::string("get_param ") + spec.name));
        }
    }
    for (const auto &s : c.reference) {
        const float f = static_cast<float>(s.value_rad);
        r.link_tx.push_back(frame(s.at_s, hlink::MsgType::SetReference, &f, 4, "set_reference " + std::to_string(s.value_rad)));
    }
    // Heartbeat: the reference in force, re-sent, so the firmware's link-silence failsafe
    // sees a live link (as a ground station would keep sending set-points).
    if (c.link_heartbeat_s > 0) {
        for (double t = c.setup_at_s + c.link_heartbeat_s; t < c.duration_s; t += c.link_heartbeat_s) {
            double ref = 0;
            for (const auto &s : c.reference)
                if (s.at_s <= t) ref = s.value_rad;
            const float f = static_cast<float>(ref);
            r.link_tx.push_back(frame(t, hlink::MsgType::SetReference, &f, 4, "heartbeat"));
        }
    }
    return r;
}

std::string qemu_opt_value(const std::string &value) {
    std::string out;
    for (char ch : value) out += ch == ',' ? std::string(",,") : std::string(1, ch);
    return out;
}

int icount_shift(unsigned instruction_ns) {
    int shift = 0;
    while ((1u << shift) < instruction_ns) ++shift;
    return shift;
}

RunOutcome run_emulator(const Installation &inst, const Case &c, const FlashImage &image, const std::string &dir) {
    RunOutcome out;
    for (const auto &[what, path] : {std::pair{"emulator", inst.qemu}, std::pair{"rig library", inst.rig_library},
                                     std::pair{"coverage plugin", c.coverage ? inst.coverage_plugin : inst.qemu}}) {
        if (!fs::exists(path)) {
            out.error = std::string(what) + " not found at " + path + " (build the project first: see README)";
            return out;
        }
    }
    const std::string image_path = dir + "/image.bin";
    {
        std::ofstream img(image_path, std::ios::binary);
        img.write(reinterpret_cast<const char *>(image.flash.data()), static_cast<std::streamsize>(image.flash.size()));
        std::ofstream cfg(dir + "/run.json");
        cfg << to_json(make_run_config(c, dir)) << "\n";
        if (!img || !cfg) {
            out.error = "cannot write into bundle " + dir;
            return out;
        }
    }
    fs::remove(dir + "/status.json");
    fs::remove(dir + "/coverage.raw");
    // Option values escaped as QEMU's option parser reads them (a ',' doubled): nothing in a
    // path, whatever a case or a folder is called, can add an option of its own (lib=...).
    const std::string machine = "stm32f072-rig,lib=" + qemu_opt_value(inst.rig_library) +
                                ",config=" + qemu_opt_value(dir + "/run.json");
    const std::string icount = "shift=" + std::to_string(icount_shift(c.instruction_ns)) + ",sleep=off";
    std::vector<std::string> args = {inst.qemu, "-M", machine, "-kernel", image_path, "-icount", icount,
                                     "-nographic", "-nodefaults", "-monitor", "none", "-serial", "none"};
    // The coverage plugin only counts (emulator/plugins/hil_coverage.c): the run is the same run.
    // Its call paths take an exception entry from the vector table's handlers.
    if (c.coverage) {
        std::string plugin = qemu_opt_value(inst.coverage_plugin) + ",out=" + qemu_opt_value(dir + "/coverage.raw");
        char hex[24];
        std::string handlers;
        for (const uint64_t a : exception_entries(image.flash)) {
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(a));
            handlers += (handlers.empty() ? "" : ":") + std::string(hex);
        }
        if (!handlers.empty()) plugin += ",handlers=" + handlers;
        if (const uint64_t reset = reset_entry(image.flash)) {
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(reset));
            plugin += ",reset=" + std::string(hex);
        }
        std::string jumps;
        for (const uint64_t a : c.switch_helpers) {
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(a));
            jumps += (jumps.empty() ? "" : ":") + std::string(hex);
        }
        if (!jumps.empty()) plugin += ",jumps=" + jumps;
        if (c.profile_entry) {
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(c.profile_entry));
            plugin += ",focus=" + std::string(hex);
        }
        if (c.profile_until) {
            std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(c.profile_until));
            plugin += ",until=" + std::string(hex);
        }
        args.insert(args.end(), {"-plugin", plugin});
    }
    if (!c.fast_forward) args.insert(args.end(), {"-global", "hil-bridge.fast-forward=off"});
    if (c.gdb_port) {  // loopback only: nothing the bench opens listens beyond this machine
        args.insert(args.end(), {"-gdb", "tcp:127.0.0.1:" + std::to_string(c.gdb_port), "-S"});
        std::printf("hil: QEMU waits for gdb: gdb-multiarch %s -ex 'target remote 127.0.0.1:%u'\n",
                    c.image.empty() ? "IMAGE.elf" : c.image.c_str(), c.gdb_port);
        std::fflush(stdout);
    }
    const auto t_start = std::chrono::steady_clock::now();
    std::fflush(nullptr);  // the child must not inherit unwritten output
    // posix_spawn, not fork: no copy-on-write of this process's pages for a child that only
    // execs. QEMU's output (stdout and stderr) goes to the bundle's qemu.log.
    const std::string log = dir + "/qemu.log";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0666);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int spawn_error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawn_error != 0) {
        out.error = "cannot start " + inst.qemu + " with its output to " + log + ": " + std::strerror(spawn_error);
        return out;
    }
    track_child(pid);  // a SIGINT/SIGTERM to hil run stops QEMU too
    int status = 0;
    bool done = false;
    // Woken the moment QEMU exits (a pidfd becomes readable), or at the wall-time limit;
    // polling with a back-off only where pidfd_open is missing.
    const int pidfd = static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
    auto delay = std::chrono::microseconds(200);
    while (!done) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (pidfd >= 0 && !c.gdb_port) {
            const double left = c.wall_timeout_s -
                                std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
            pollfd p{pidfd, POLLIN, 0};
            poll(&p, 1, static_cast<int>(std::clamp(left * 1e3, 0.0, 1e3)) + 1);
        }
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        if (elapsed > c.wall_timeout_s && !c.gdb_port) {  // a debugging session takes what it takes
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            untrack_child(pid);
            if (pidfd >= 0) close(pidfd);
            out.wall_s = elapsed;
            out.error = "emulator did not finish within the wall-time limit of " + std::to_string(c.wall_timeout_s) +
                        " s (wall_timeout_s); killed. The bundle so far is kept.";
            return out;
        }
        if (pidfd < 0 || c.gdb_port) {
            std::this_thread::sleep_for(delay);
            delay = std::min(delay * 2, std::chrono::microseconds(20000));
        }
    }
    untrack_child(pid);
    if (pidfd >= 0) close(pidfd);
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    // QEMU's own diagnosis ("qemu: fatal: Lockup ...", "qemu-system-arm: ...") beats its register dump.
    std::string tail;
    {
        std::ifstream log(dir + "/qemu.log");
        std::string line, fatal;
        while (std::getline(log, line)) {
            if (fatal.empty() && (line.rfind("qemu", 0) == 0)) fatal = line;
            tail = line;
        }
        if (!fatal.empty()) tail = fatal;
    }
    if (!fs::exists(dir + "/status.json")) {
        out.error = "emulator exited before the end of the case (" +
                    (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) : "exit code " + std::to_string(WEXITSTATUS(status))) +
                    "): " + (tail.empty() ? "no message" : tail) + " (see " + dir + "/qemu.log)";
        return out;
    }
    out.ok = true;
    return out;
}

}  // namespace hil
