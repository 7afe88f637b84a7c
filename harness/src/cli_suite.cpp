// SPDX-License-Identifier: MIT
// hil suite, gate, merge (a suite over cores and machines, the release verdict) and
// hil sweep, search (one case over a setting): each run is its own `hil run`.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "board_file.hpp"
#include "campaign_stats.hpp"
#include "case_file.hpp"
#include "case_matrix.hpp"
#include "children.hpp"
#include "cli.hpp"
#include "coverage.hpp"
#include "coverage_criteria.hpp"
#include "cli_options.hpp"
#include "evaluate.hpp"
#include "image.hpp"
#include "image_trailer.hpp"
#include "runner.hpp"
#include "shards.hpp"

namespace fs = std::filesystem;

namespace hil {
namespace {

// One case of a suite: its file, and its path under the suite folder without ".yaml"
// (which names its bundle folder: unique, since two files cannot share a path); a matrix
// case is one SuiteCase per instance, rel REL@K.
struct SuiteCase {
    std::string file, rel;
    long instance = -1;  // hil run --instance K
};

// A folder of campaigns (cases with a matrix, hundreds of runs each) below the suite's own
// folder is left out, as the rig presets are: `hil suite DIR/campaigns` runs them.
bool in_campaigns_folder(const fs::path &rel_file) {
    for (const auto &part : rel_file.parent_path())
        if (part == "campaigns") return true;
    return false;
}

// A matrix case's instances, each its own SuiteCase; the matrix and its first instance
// checked here, so a bad path or distribution is one error naming the file and line.
void add_instances(const SuiteCase &file, const std::string &board, std::vector<SuiteCase> &cases) {
    const std::string text = read_small_file(file.file);
    const Reader r(file.file);
    const YAML::Node root = load_yaml(r, text);
    const CaseMatrix m = read_matrix(r, root);
    if (!m.present) {
        cases.push_back(file);
        return;
    }
    CaseOptions options;
    options.board_override = board;
    const Installation inst = Installation::locate();
    const Case base = parse_case(matrix_base_yaml(root), file.file, inst.rigs_dir, options);
    parse_case(matrix_instance(r, root, m, 0, base).yaml, file.file, inst.rigs_dir, options);
    for (size_t k = 0; k < m.instances; ++k) cases.push_back({file.file, file.rel + "@" + std::to_string(k), static_cast<long>(k)});
}

// The cases under a folder (rig presets excluded), sorted, so every shard sees one order.
// Refused rather than skipped, since a skipped case would pass the gate untested: a file
// named *.yml or *.YAML, and a symbolic link (it could point anywhere).
std::vector<SuiteCase> cases_under(const std::string &dir, const std::string &board) {
    std::vector<SuiteCase> cases;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path &p = it->path();
        std::string ext = p.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
        if (ext != ".yaml" && ext != ".yml") continue;
        if (p.parent_path().filename() == "rigs" || in_campaigns_folder(fs::path(p).lexically_relative(dir))) continue;
        if (it->is_symlink()) throw InputError(p.string() + ": a symbolic link; a suite takes case files, not links");
        if (p.extension() != ".yaml")
            throw InputError(p.string() + ": a case file ends in .yaml (rename it; the suite refuses it rather than skip it)");
        if (!it->is_regular_file()) continue;
        cases.push_back({p.string(), fs::path(p).lexically_relative(dir).replace_extension().generic_string()});
    }
    if (ec) throw InputError(dir + ": cannot list it: " + ec.message());
    std::sort(cases.begin(), cases.end(), [](const SuiteCase &a, const SuiteCase &b) { return a.rel < b.rel; });
    std::vector<SuiteCase> expanded;
    for (const auto &c : cases) add_instances(c, board, expanded);
    return expanded;
}

// What the suite was: every case's path and text, hashed, so shards can show they ran one suite.
std::string suite_digest(const std::vector<SuiteCase> &cases) {
    std::vector<uint8_t> all;
    for (const auto &c : cases) {
        all.insert(all.end(), c.rel.begin(), c.rel.end());
        all.push_back(0);
        std::ifstream in(c.file, std::ios::binary);
        std::vector<char> buf(1u << 20);
        in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
        all.insert(all.end(), buf.begin(), buf.begin() + in.gcount());
        all.push_back(0);
    }
    return sha256_hex(all);
}


// Runs `cases`, `jobs` at a time, each as its own `hil run` (plus `extra` arguments) into
// OUT/<its path under the suite>, with a progress line per finished case.
std::vector<CaseResult> run_cases(const std::vector<SuiteCase> &cases, const std::string &out, unsigned jobs,
                                  const std::vector<std::string> &extra) {
    fs::create_directories(out);
    stop_children_on_signals(SIGTERM);  // each hil run then stops its own emulator
    const std::string self = fs::read_symlink("/proc/self/exe").string();
    const pid_t suite_pid = getpid();
    std::vector<CaseResult> results(cases.size());
    for (size_t i = 0; i < cases.size(); ++i) results[i] = {cases[i].file, cases[i].rel, out + "/" + cases[i].rel};
    struct Running { pid_t pid; size_t index; std::chrono::steady_clock::time_point start; };
    std::vector<Running> running;
    size_t next = 0, done = 0;
    while (done < cases.size()) {
        while (running.size() < jobs && next < cases.size()) {
            const std::string &bundle = results[next].bundle;
            fs::create_directories(bundle);
            std::vector<std::string> argv_s = {self, "run", cases[next].file, "--out", bundle};
            if (cases[next].instance >= 0) argv_s.insert(argv_s.end(), {"--instance", std::to_string(cases[next].instance)});
            argv_s.insert(argv_s.end(), extra.begin(), extra.end());
            std::fflush(nullptr);
            const pid_t pid = fork();
            if (pid == 0) {
                prctl(PR_SET_PDEATHSIG, SIGTERM);  // the suite killed outright: its runs stop too
                if (getppid() != suite_pid) _exit(kHarnessError);
                if (!std::freopen((bundle + "/hil.log").c_str(), "w", stdout)) _exit(kHarnessError);
                dup2(fileno(stdout), fileno(stderr));
                std::vector<char *> argv;
                for (auto &a : argv_s) argv.push_back(a.data());
                argv.push_back(nullptr);
                execv(self.c_str(), argv.data());
                _exit(kHarnessError);
            }
            if (pid > 0) track_child(pid);
            running.push_back({pid, next++, std::chrono::steady_clock::now()});
        }
        int status = 0;
        const pid_t pid = wait(&status);
        if (pid < 0) break;  // no child left: nothing more will finish
        for (auto it = running.begin(); it != running.end(); ++it) {
            if (it->pid != pid) continue;
            untrack_child(pid);
            CaseResult &r = results[it->index];
            r.code = WIFEXITED(status) ? WEXITSTATUS(status) : kHarnessError;
            r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
            ++done;
            std::printf("[%zu/%zu] %-32s %-5s %5.1f s  %s\n", done, cases.size(), r.rel.c_str(),
                        r.code == kPass ? "PASS" : r.code == kFail ? "FAIL" : "ERROR", r.wall_s, (r.bundle + "/hil.log").c_str());
            std::fflush(stdout);
            running.erase(it);
            break;
        }
    }
    for (auto &r : results)
        if (r.code < 0) r.code = kHarnessError;  // never started or never reaped: not a pass
    return results;
}

std::vector<SuiteCase> shard_of(const std::vector<SuiteCase> &cases, const ShardSlice &slice) {
    std::vector<SuiteCase> mine;
    for (size_t k = slice.index - 1; k < cases.size(); k += slice.count) mine.push_back(cases[k]);
    return mine;
}

// suite.json + junit.xml for a set of results; the combined exit code.
int write_suite_files(const std::string &out, const ShardInfo &info, const std::vector<CaseResult> &results,
                      const std::string &shard) {
    nlohmann::json suite = {{"kind", info.kind}, {"dir", info.dir}, {"shard", shard}, {"shard_index", info.index},
                            {"shard_count", info.count}, {"suite_cases", info.suite_cases},
                            {"suite_digest", info.suite_digest}, {"board", info.board}, {"cases", nlohmann::json::array()}};
    if (info.kind == "gate")
        suite.update({{"image", info.image}, {"image_sha256", info.image_sha256}, {"flash_sha256", info.flash_sha256},
                      {"trailer", info.trailer}, {"allow_unsealed", info.allow_unsealed}});
    if (info.coverage) suite["coverage"] = shard_coverage_json(info);
    std::string junit = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n";
    int failed = 0, errors = 0;
    // A matrix case's instances count as their campaign's verdict (a shard's by its errors only).
    const CampaignOutcome campaigns = judge_campaigns(out, results, info.count == 1);
    for (const auto &[name, code] : campaigns.codes) {
        failed += code == kFail;
        errors += code != kPass && code != kFail;
    }
    for (const auto &line : campaigns.lines) std::printf("%s\n", line.c_str());
    for (size_t i = 0; i < results.size(); ++i) {
        const CaseResult &r = results[i];
        if (!campaigns.member[i]) {
            failed += r.code == kFail;
            errors += r.code != kPass && r.code != kFail;
        }
        suite["cases"].push_back({{"case", r.file}, {"rel", r.rel}, {"bundle", r.rel}, {"verdict", verdict_word(r.code)},
                                  {"exit", r.code}, {"wall_s", r.wall_s}});
        std::ifstream j(r.bundle + "/junit.xml");
        std::string line;
        while (std::getline(j, line))
            if (line.rfind("<?xml", 0) != 0 && line.find("testsuites>") == std::string::npos) junit += line + "\n";
    }
    junit += "</testsuites>\n";
    std::ofstream(out + "/suite.json") << suite.dump(2) << "\n";
    std::ofstream(out + "/junit.xml") << junit;
    if (results.empty()) return kHarnessError;  // nothing tested is nothing passed
    return with_trailer(errors ? kHarnessError : failed ? kFail : kPass, info);
}

struct SuiteOptions {
    std::string dir, out;
    unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
    ShardSlice shard;
    std::string image;  // gate: the image every case runs
    std::string board;  // --board: the board every case runs on ("": each case's own)
    bool allow_unsealed = false;
    bool coverage = false;          // --coverage: every run records it; merged into OUT
    std::string coverage_criteria;  // gate --coverage-criteria FILE (implies --coverage)
    std::string profile_function;   // --profile-function NAME (implies --coverage)
    std::string fast_forward = "on";  // --fast-forward on|off, passed to every run
};

// The suite's coverage: every bundle's coverage.json merged into OUT (coverage.info,
// coverage.json, coverage_html/, profile.*), and the gate's criteria judged on it. A shard
// of several leaves the criteria to `hil merge`, which judges them on every shard's cases.
struct SuiteCoverage {
    bool recorded = false;
    size_t runs = 0;
    std::vector<std::string> missing;  // bundles without coverage (their run failed)
    Coverage merged;
    CoverageSummary summary;
    nlohmann::json rows = nlohmann::json::array();  // the criteria's
    bool pass = true;
    size_t deferred = 0;  // criteria left to hil merge (a shard of several)
    std::string html_error;
};

// A case's coverage.json, read back; throws InputError naming the file.
Coverage read_case_coverage(const std::string &bundle) {
    const std::string path = bundle + "/coverage.json";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": missing");
    if (fs::file_size(path, ec) > (256u << 20)) throw InputError(path + ": larger than 256 MiB");
    std::ifstream in(path);
    try {
        return coverage_from_json(nlohmann::json::parse(in, nullptr, false));
    } catch (const InputError &e) {
        const std::string why = e.what();
        const std::string prefix = "coverage.json: ";
        throw InputError(path + ": " + (why.rfind(prefix, 0) == 0 ? why.substr(prefix.size()) : why));
    }
}

// strict (merge: a shard folder is untrusted): a case with a verdict must have a readable
// coverage.json, or InputError; otherwise a bundle without one is listed as missing.
SuiteCoverage merge_suite_coverage(const std::string &out, const std::vector<CaseResult> &results, const ShardInfo &info,
                                   bool strict) {
    SuiteCoverage sc;
    std::vector<Coverage> runs;
    for (const auto &r : results) {
        try {
            runs.push_back(read_case_coverage(r.bundle));
        } catch (const InputError &) {
            if (strict && r.code != kHarnessError) throw;
            sc.missing.push_back(r.rel);
        }
    }
    sc.runs = runs.size();
    sc.recorded = !runs.empty();
    const std::vector<CoverageLimit> none, &limits = info.count == 1 ? info.coverage_limits : none;
    sc.deferred = info.coverage_limits.size() - limits.size();
    if (!sc.recorded) {
        sc.pass = limits.empty();
        for (const auto &l : limits)
            sc.rows.push_back({{"name", "coverage." + l.share}, {"pass", false}, {"message", "no case recorded coverage"}});
        return sc;
    }
    sc.merged = merge_coverage(runs);
    coverage_summary(sc.merged, "", "", sc.summary);
    sc.rows = judge_coverage(sc.merged, limits);
    for (const auto &row : sc.rows) sc.pass = sc.pass && row["pass"].get<bool>();
    const std::string title = info.kind == "gate" ? "gate " + fs::path(info.image).filename().string() : "suite " + info.dir;
    sc.html_error = write_coverage_files(out, sc.merged, title, kInstructionNs.front());
    return sc;
}

std::string coverage_line(const SuiteCoverage &sc) {
    char b[320];
    const CoverageSummary &s = sc.summary;
    std::snprintf(b, sizeof b, "lines %.1f %% (%llu of %llu), branches %.1f %% (%llu of %llu), functions %.1f %% (%llu of %llu) over %zu runs",
                  s.lines.pct(), static_cast<unsigned long long>(s.lines.hit), static_cast<unsigned long long>(s.lines.found),
                  s.branches.pct(), static_cast<unsigned long long>(s.branches.hit), static_cast<unsigned long long>(s.branches.found),
                  s.functions.pct(), static_cast<unsigned long long>(s.functions.hit), static_cast<unsigned long long>(s.functions.found),
                  sc.runs);
    return b;
}

// gate.md's coverage section and gate.json's "coverage".
void append_gate_coverage(const std::string &out, const SuiteCoverage &sc) {
    nlohmann::json gate = nlohmann::json::object();
    if (std::ifstream in(out + "/gate.json"); in) gate = nlohmann::json::parse(in, nullptr, false);
    std::ofstream md(out + "/gate.md", std::ios::app);
    md << "\n## Firmware coverage\n\n";
    if (!sc.recorded) {
        md << "No case recorded coverage.\n";
    } else {
        md << "- " << coverage_line(sc) << "\n- report: [coverage_html/index.html](coverage_html/index.html)"
           << (sc.html_error.empty() ? "" : " (" + sc.html_error + ")") << "; lcov tracefile `coverage.info`; profile `profile.folded`, `profile.svg`\n";
        if (sc.merged.stack_deepest_bytes >= 0)
            md << "- deepest stack (SP-relative stores): " << sc.merged.stack_deepest_bytes << " bytes, in `" << sc.merged.stack_deepest_in << "`\n";
        if (!sc.missing.empty()) {
            md << "- without coverage (their run failed):";
            for (const auto &m : sc.missing) md << " `" << m << "`";
            md << "\n";
        }
    }
    if (sc.deferred)
        md << "- coverage criteria (" << sc.deferred << "): judged by `hil merge` on the coverage of every shard, not on this one's\n";
    if (!sc.rows.empty()) {
        md << "\n| coverage criterion | verdict | detail |\n|---|---|---|\n";
        for (const auto &row : sc.rows) {
            std::string msg = row.value("message", std::string());
            for (char &ch : msg)
                if (ch == '|' || ch == '\n') ch = ' ';
            md << "| " << row.value("name", std::string()) << " | " << (row.value("pass", false) ? "PASS" : "FAIL") << " | " << msg << " |\n";
        }
    }
    if (sc.recorded) {
        md << "\nFunctions no case entered:";
        size_t n = 0;
        for (const auto &f : sc.merged.functions)
            if (!f.entries && !f.file.empty()) md << (n++ ? ", " : " ") << "`" << f.name << "`";
        md << (n ? "" : " none") << "\n";
    }
    if (gate.is_object()) {
        nlohmann::json cov = {{"recorded", sc.recorded}, {"runs", sc.runs}, {"missing", sc.missing}, {"criteria", sc.rows},
                              {"criteria_left_to_merge", sc.deferred}, {"pass", sc.pass}};
        if (sc.recorded)
            cov.update({{"lines_pct", sc.summary.lines.pct()}, {"branches_pct", sc.summary.branches.pct()},
                        {"functions_pct", sc.summary.functions.pct()}, {"report", "coverage_html/index.html"}});
        gate["coverage"] = cov;
        std::ofstream(out + "/gate.json") << gate.dump(2) << "\n";
    }
}

// The options suite and gate share. A board file becomes an absolute path: each run starts elsewhere.
void add_suite_options(CLI::App &cmd, SuiteOptions &o, const char *default_out) {
    add_out(cmd, o.out, "DIR", std::string("the bundles' folder, and the results' (default ") + default_out + ")");
    cmd.add_flag("--coverage", o.coverage,
                 "every run records firmware coverage (hil run --coverage); merged into\n"
                 "OUT/coverage.info, OUT/coverage.json and OUT/coverage_html/");
    cmd.add_option("--profile-function", o.profile_function,
                   "with coverage (implied): every run profiles the worst activation of this\n"
                   "function apart (hil run --profile-function); the worst of all runs is kept")
        ->type_name("NAME")
        ->check([](const std::string &v) { return v.empty() ? std::string("an empty name") : std::string(); });
    add_fast_forward(cmd, o.fast_forward);
    o.out = default_out;
    add_jobs(cmd, o.jobs);
    add_shard(cmd, o.shard);
    add_board(cmd, o.board, "every case on this board (boards/NAME.yaml or a board file), whatever the case names")
        ->transform(CLI::Validator(
            [](std::string &ref) {
                if (!is_preset_name(ref)) ref = fs::absolute(ref).lexically_normal().string();
                return std::string();
            },
            "", "absolute"));
}

// The folder of cases, as suite's DIR and gate's --suite.
CLI::Validator folder_of_cases() {
    return CLI::Validator([](std::string &dir) { return fs::is_directory(dir) ? std::string() : dir + " is not a folder of cases"; },
                          "", "folder_of_cases");
}

// The suite's cases and this shard's slice; false (and the reason printed) if there is
// nothing to run: a suite or shard that ran no case is never a pass.
bool plan_shard(const char *cmd, const SuiteOptions &o, ShardInfo &info, std::vector<SuiteCase> &mine) {
    std::vector<SuiteCase> all;
    try {
        all = cases_under(o.dir, o.board);
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil %s: %s\n", cmd, e.what());
        return false;
    }
    if (all.empty()) { std::fprintf(stderr, "hil %s: no cases (*.yaml) under %s\n", cmd, o.dir.c_str()); return false; }
    mine = shard_of(all, o.shard);
    if (mine.empty()) {
        std::fprintf(stderr, "hil %s: shard %u/%u of %zu cases holds none (use at most %zu shards)\n", cmd, o.shard.index,
                     o.shard.count, all.size(), all.size());
        return false;
    }
    info.dir = o.dir;
    info.board = o.board;
    info.index = o.shard.index;
    info.count = o.shard.count;
    for (const auto &c : all) info.suite_cases.push_back(c.rel);
    info.suite_digest = suite_digest(all);
    return true;
}

std::vector<std::string> board_args(const SuiteOptions &o) {
    return o.board.empty() ? std::vector<std::string>{} : std::vector<std::string>{"--board", o.board};
}

const char *kSuiteDetails =
    "Runs every *.yaml case under DIR (not cases/rigs), N at a time, with a progress line\n"
    "per case; each bundle is OUT/<the case's path under DIR>. Writes OUT/suite.json and\n"
    "OUT/junit.xml. --shard i/n runs the i-th of n interleaved slices of the sorted cases,\n"
    "for a CI matrix; `hil merge` joins the shards' folders. Exit 0 only if every case\n"
    "passed; a suite (or shard) of no case, a *.yml file or a symbolic link among the cases\n"
    "is a harness error (2).";

// The release gate: every case of a suite on one image; exit 0 only if all pass.
const char *kGateDetails =
    "Runs every case under DIR on IMAGE (ELF, HEX or bin; it replaces each case's image)\n"
    "and writes OUT/gate.json and OUT/gate.md: the image's SHA-256, its trailer check,\n"
    "each case's verdict, its failed criteria and its timing margins against the 5 ms\n"
    "period. Exit 0 only if every case passed and the image ends in a trailer that matches\n"
    "it (the CRC-32 the firmware checks at boot; --allow-unsealed: an image built without\n"
    "one, reported but not failed). A failed criterion or trailer is 1; any harness error\n"
    "(bad image, bad case, emulator died, no case to run) is 2. With --board, the image is\n"
    "the one built for that board.";

// gate.json and gate.md: the image, each case's verdict, failed criteria and margins,
// read from each case's own bundle.
void write_gate_report(const std::string &out, const ShardInfo &info, const std::string &format, size_t flash_bytes,
                       const std::vector<CaseResult> &results, const std::string &shard, int code) {
    nlohmann::json gate = {{"image", info.image}, {"suite", info.dir}, {"sha256", info.image_sha256},
                           {"flash_sha256", info.flash_sha256}, {"format", format}, {"flash_bytes", flash_bytes},
                           {"trailer", {{"ok", info.trailer.empty()}, {"detail", info.trailer}, {"allowed", info.allow_unsealed}}},
                           {"shard", shard}, {"suite_digest", info.suite_digest}, {"board", info.board}, {"cases", nlohmann::json::array()}};
    for (const auto &r : results) {
        nlohmann::json c = {{"case", r.rel}, {"bundle", r.bundle}, {"verdict", verdict_word(r.code)}};
        nlohmann::json verdict = nlohmann::json::object(), metrics = nlohmann::json::object();
        if (std::ifstream v(r.bundle + "/verdict.json"); v) verdict = nlohmann::json::parse(v, nullptr, false);
        if (std::ifstream m(r.bundle + "/metrics.json"); m) metrics = nlohmann::json::parse(m, nullptr, false);
        nlohmann::json failed = nlohmann::json::array();
        if (verdict.is_object() && verdict.contains("criteria") && verdict["criteria"].is_array())
            for (const auto &cr : verdict["criteria"])
                if (cr.is_object() && !cr.value("pass", false)) failed.push_back(cr.value("message", cr.value("name", std::string("?"))));
        c["failed_criteria"] = failed;
        if (verdict.is_object() && verdict.contains("harness_error") && verdict["harness_error"].is_string())
            c["error"] = verdict["harness_error"];
        else if (r.code == kHarnessError)
            c["error"] = "harness error: see " + r.bundle + "/hil.log";
        const nlohmann::json d = metrics.is_object() ? metrics.value("deadline", nlohmann::json::object()) : nlohmann::json::object();
        const nlohmann::json worst = d.is_object() ? d.value("worst_latency_us", nlohmann::json()) : nlohmann::json();
        c["worst_latency_us"] = worst;
        c["deadline_margin_us"] = worst.is_number() ? nlohmann::json(kLoopPeriodS * 1e6 - worst.get<double>()) : nlohmann::json();
        c["missed_periods"] = d.is_object() ? d.value("missed_periods", nlohmann::json()) : nlohmann::json();
        gate["cases"].push_back(c);
    }
    gate["verdict"] = verdict_word(code);
    std::ofstream(out + "/gate.json") << gate.dump(2) << "\n";
    std::ofstream md(out + "/gate.md");
    md << "# Release gate: " << (code == kPass ? "RELEASABLE" : "NOT RELEASABLE") << "\n\n"
       << "- image: `" << info.image << "` (" << format << ", " << flash_bytes << " bytes of flash)\n"
       << "- sha256: `" << info.image_sha256 << "`\n"
       << "- image trailer: " << (info.trailer.empty() ? std::string("CRC-32 matches the image")
                                  : (info.allow_unsealed ? "not checked (--allow-unsealed): " : "FAILS: ") + info.trailer) << "\n"
       << "- board: " << (info.board.empty() ? std::string("each case's own") : "`" + info.board + "`") << "\n"
       << "- suite: `" << info.dir << "` (digest `" << info.suite_digest.substr(0, 16)
       << "`), shard " << shard << ", " << results.size() << " cases\n\n"
       << "| case | verdict | worst latency [us] | margin to 5 ms [us] | missed periods | failed criteria |\n"
       << "|---|---|---|---|---|---|\n";
    const auto cell = [](std::string text) {  // a Markdown table cell: no row or column breaks from a message
        for (char &ch : text)
            if (ch == '|' || ch == '\n' || ch == '\r') ch = ' ';
        return text;
    };
    for (const auto &c : gate["cases"]) {
        const auto num = [](const nlohmann::json &x) { return x.is_number() ? std::to_string(std::lround(x.get<double>())) : std::string("-"); };
        std::string why;
        for (const auto &f : c["failed_criteria"]) why += (why.empty() ? "" : "; ") + (f.is_string() ? f.get<std::string>() : f.dump());
        if (c.contains("error")) why += (why.empty() ? "" : "; ") + c["error"].get<std::string>();
        md << "| " << cell(c["case"].get<std::string>()) << " | " << c["verdict"].get<std::string>() << " | "
           << num(c["worst_latency_us"]) << " | " << num(c["deadline_margin_us"]) << " | " << num(c["missed_periods"]) << " | "
           << cell(why) << " |\n";
    }
}

// gate.md's campaign section: the statistics and campaign criteria (campaign.md), if the suite had any.
void append_campaigns_to_gate(const std::string &out) {
    std::ifstream in(out + "/campaign.md");
    if (!in) return;
    std::ofstream(out + "/gate.md", std::ios::app) << "\n" << in.rdbuf();
}

int cmd_suite(const SuiteOptions &o) {
    ShardInfo info;
    std::vector<SuiteCase> cases;
    if (!plan_shard("suite", o, info, cases)) return kHarnessError;
    const std::string shard = std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::string> extra = board_args(o);
    const bool coverage = o.coverage || !o.profile_function.empty();
    if (o.fast_forward != "on") extra.insert(extra.end(), {"--fast-forward", o.fast_forward});
    info.coverage = coverage;
    info.profile_function = o.profile_function;
    if (coverage) extra.insert(extra.end(), {"--coverage", "--no-coverage-html"});  // one merged report
    if (!o.profile_function.empty()) extra.insert(extra.end(), {"--profile-function", o.profile_function});
    const std::vector<CaseResult> results = run_cases(cases, o.out, o.jobs, extra);
    const int code = write_suite_files(o.out, info, results, shard);
    if (coverage) {
        const SuiteCoverage sc = merge_suite_coverage(o.out, results, info, false);
        std::printf("coverage: %s; %s/coverage_html/index.html\n", sc.recorded ? coverage_line(sc).c_str() : "none recorded", o.out.c_str());
    }
    int passed = 0;
    for (const auto &r : results) passed += r.code == kPass;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("suite %s (shard %s, %zu of %zu cases): %d passed, %zu not in %.1f s on %u jobs; bundles in %s\n",
                o.dir.c_str(), shard.c_str(), cases.size(), info.suite_cases.size(), passed, results.size() - passed, wall,
                o.jobs, o.out.c_str());
    return code;
}

// The gate's coverage in gate.md and gate.json, and on the terminal.
void report_gate_coverage(const std::string &out, const SuiteCoverage &sc) {
    append_gate_coverage(out, sc);
    std::printf("gate: coverage: %s\n", sc.recorded ? coverage_line(sc).c_str() : "none recorded");
    for (const auto &row : sc.rows)
        std::printf("  %s %s\n", row.value("pass", false) ? "PASS" : "FAIL", row.value("message", std::string()).c_str());
    if (sc.deferred) std::printf("  coverage criteria (%zu): judged by hil merge on every shard's coverage\n", sc.deferred);
}

int cmd_gate(const SuiteOptions &o) {
    fs::create_directories(o.out);
    const auto refuse = [&](const std::string &why) {
        const nlohmann::json gate = {{"image", o.image}, {"suite", o.dir}, {"verdict", "error"}, {"error", why}};
        std::ofstream(o.out + "/gate.json") << gate.dump(2) << "\n";
        std::ofstream(o.out + "/gate.md") << "# Release gate: NOT RELEASABLE\n\nHarness error: " << why << "\n";
        std::fprintf(stderr, "hil gate: %s\nGATE: NOT RELEASABLE (harness error); report %s/gate.json\n", why.c_str(), o.out.c_str());
        return kHarnessError;
    };
    FlashImage image;
    try {
        image = load_image(o.image);
    } catch (const std::exception &e) {
        return refuse(e.what());
    }
    ShardInfo info;
    info.kind = "gate";
    info.image = o.image;
    info.image_sha256 = image.sha256;
    info.flash_sha256 = sha256_hex(image.flash);
    info.allow_unsealed = o.allow_unsealed;
    if (!check_image_trailer(image, info.trailer) && info.trailer.empty()) info.trailer = "trailer check failed";
    std::printf("gate: image trailer: %s\n", info.trailer.empty() ? "CRC-32 matches the image" : info.trailer.c_str());
    std::vector<CoverageLimit> coverage_limits;
    if (!o.coverage_criteria.empty()) {
        try {
            coverage_limits = load_coverage_limits_file(o.coverage_criteria);
        } catch (const InputError &e) {
            return refuse(std::string("bad coverage criteria: ") + e.what());
        }
    }
    const bool coverage = o.coverage || !coverage_limits.empty() || !o.profile_function.empty();
    info.coverage = coverage;
    info.profile_function = o.profile_function;
    info.coverage_limits = coverage_limits;
    std::vector<SuiteCase> cases;
    if (!plan_shard("gate", o, info, cases)) return refuse("no case to run under " + o.dir + " (see above)");
    const std::string shard = std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count);
    std::printf("gate: %s (sha256 %s) on %zu cases of %s\n", o.image.c_str(), image.sha256.c_str(), cases.size(), o.dir.c_str());
    std::vector<std::string> extra = {"--image", o.image};
    for (const auto &a : board_args(o)) extra.push_back(a);
    if (o.fast_forward != "on") extra.insert(extra.end(), {"--fast-forward", o.fast_forward});
    if (coverage) extra.insert(extra.end(), {"--coverage", "--no-coverage-html"});  // one merged report
    if (!o.profile_function.empty()) extra.insert(extra.end(), {"--profile-function", o.profile_function});
    const std::vector<CaseResult> results = run_cases(cases, o.out, o.jobs, extra);
    int code = write_suite_files(o.out, info, results, shard);
    SuiteCoverage sc;
    if (coverage) {
        sc = merge_suite_coverage(o.out, results, info, false);
        if (!sc.pass && code == kPass) code = kFail;  // a coverage criterion failed: not releasable
    }
    write_gate_report(o.out, info, image.format, image.flash.size(), results, shard, code);
    append_campaigns_to_gate(o.out);
    if (coverage) report_gate_coverage(o.out, sc);
    int passed = 0;
    for (const auto &r : results) passed += r.code == kPass;
    std::printf("GATE: %s: %d of %zu cases passed; report %s/gate.md\n", code == kPass ? "RELEASABLE" : "NOT RELEASABLE", passed,
                results.size(), o.out.c_str());
    return code;
}

// Joins the folders of the shards of one suite or gate into one result, fail-closed:
// every slice exactly once, one suite, one image, every verdict from its own bundle.
int cmd_merge(const std::string &out, const std::vector<std::string> &dirs) {
    std::vector<Shard> shards;
    try {
        for (const auto &d : dirs) shards.push_back(read_shard(d));
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil merge: %s\nMERGE: NOT RELEASABLE (harness error)\n", e.what());
        return kHarnessError;
    }
    if (const std::string why = check_shards(shards); !why.empty()) {
        std::fprintf(stderr, "hil merge: %s\nMERGE: NOT RELEASABLE (harness error)\n", why.c_str());
        return kHarnessError;
    }
    std::vector<CaseResult> results;
    for (const auto &sh : shards) results.insert(results.end(), sh.results.begin(), sh.results.end());
    std::sort(results.begin(), results.end(), [](const CaseResult &a, const CaseResult &b) { return a.rel < b.rel; });
    fs::create_directories(out);
    ShardInfo merged = shards.front().info;
    merged.index = 1;
    merged.count = 1;
    std::string format = "?";
    size_t flash_bytes = 0;
    if (merged.kind == "gate") {
        // The trailer checked again on the image as a bundle ran it (each bundle's image.bin
        // was checked against the gated image's SHA above), not taken from suite.json.
        merged.trailer = "no bundle holds the image";
        for (const auto &r : results) {
            try {
                const FlashImage img = load_image(r.bundle + "/image.bin");
                format = "bin", flash_bytes = img.flash.size();
                if (!check_image_trailer(img, merged.trailer) && merged.trailer.empty()) merged.trailer = "trailer check failed";
                break;
            } catch (const std::exception &) {
            }
        }
    }
    // Coverage merged from the cases' own bundles, as the unsharded run merges it, and the
    // gate's coverage criteria judged on the whole suite.
    SuiteCoverage sc;
    if (merged.coverage) {
        try {
            sc = merge_suite_coverage(out, results, merged, true);
        } catch (const InputError &e) {
            std::fprintf(stderr, "hil merge: %s\nMERGE: NOT RELEASABLE (harness error)\n", e.what());
            return kHarnessError;
        }
    }
    int code = write_suite_files(out, merged, results, "merged");
    if (!sc.pass && code == kPass) code = kFail;  // a coverage criterion failed: not releasable
    if (merged.kind == "gate") {
        write_gate_report(out, merged, format, flash_bytes, results, "merged from " + std::to_string(shards.size()), code);
        append_campaigns_to_gate(out);
        if (merged.coverage) report_gate_coverage(out, sc);
    } else if (merged.coverage) {
        std::printf("coverage: %s; %s/coverage_html/index.html\n", sc.recorded ? coverage_line(sc).c_str() : "none recorded", out.c_str());
    }
    int passed = 0;
    for (const auto &r : results) passed += r.code == kPass;
    std::printf("merged %zu shards: %d of %zu cases passed; %s/suite.json\n", dirs.size(), passed, results.size(), out.c_str());
    if (merged.kind == "gate")
        std::printf("GATE: %s: %d of %zu cases passed (sha256 %s); report %s/gate.md\n", code == kPass ? "RELEASABLE" : "NOT RELEASABLE",
                    passed, results.size(), merged.image_sha256.c_str(), out.c_str());
    return code;
}

// Timing under a slower chip: the case at every instruction cost, and the slowest at
// which the 5 ms deadline still holds (no missed period, worst latency within 5 ms).
int cmd_sweep(const std::string &case_path, const std::string &out) {
    unsigned slowest = 0;
    bool nominal_holds = false;
    std::vector<std::string> rows;
    for (const unsigned ns : kInstructionNs) {
        const std::string dir = out + "/ns" + std::to_string(ns);
        const std::vector<CaseResult> r = run_cases({{case_path, fs::path(case_path).stem().string()}}, dir, 1, {"--instruction-ns", std::to_string(ns), "--quiet"});
        nlohmann::json m = nlohmann::json::object();
        if (std::ifstream in(r[0].bundle + "/metrics.json"); in) m = nlohmann::json::parse(in, nullptr, false);
        const nlohmann::json d = m.is_object() ? m.value("deadline", nlohmann::json::object()) : nlohmann::json::object();
        const double missed = d.value("missed_periods", -1.0);
        const nlohmann::json worst = d.value("worst_latency_us", nlohmann::json());
        const double work = m.is_object() && m.contains("firmware") ? m["firmware"].value("max_work_us", -1.0) : -1.0;
        const bool holds = r[0].code != kHarnessError && missed == 0 && worst.is_number() && worst.get<double>() <= kLoopPeriodS * 1e6;
        if (holds) slowest = ns;
        if (ns == kInstructionNs.front()) nominal_holds = holds;
        char line[160];
        std::snprintf(line, sizeof line, "  %4u ns (%5.1f MHz equivalent)  %-5s  missed %4.0f  worst latency %8s us  max work %6.0f us  %s",
                      ns, 48.0 * 32 / ns, verdict_word(r[0].code), missed,
                      worst.is_number() ? std::to_string(std::lround(worst.get<double>())).c_str() : "-", work,
                      holds ? "deadline holds" : "deadline missed");
        rows.push_back(line);
    }
    std::printf("sweep of %s:\n", case_path.c_str());
    for (const auto &l : rows) std::puts(l.c_str());
    if (slowest) std::printf("slowest setting that holds the deadline: %u ns per instruction (%.1f MHz equivalent)\n", slowest, 48.0 * 32 / slowest);
    else std::printf("the deadline holds at no setting\n");
    return nominal_holds ? kPass : kFail;
}


// Bisection on one firmware parameter until a metric meets a target (the metric must be
// monotone in the parameter over the range), e.g. the PD kd with the CNF's overshoot (Fig. 8).
struct SearchOptions {
    std::string case_path, param, metric, out = "out/search";
    double target = NAN, lo = NAN, hi = NAN;
    int iterations = 10;
};

int cmd_search(const SearchOptions &o) {
    const auto measure = [&](double v, int k) {
        char value[32];
        std::snprintf(value, sizeof value, "%.6g", v);
        const std::string dir = o.out + "/run" + std::to_string(k);
        const auto r = run_cases({{o.case_path, fs::path(o.case_path).stem().string()}}, dir, 1, {"--param", o.param + "=" + value, "--quiet"});
        nlohmann::json m = nlohmann::json::object();
        if (std::ifstream in(r[0].bundle + "/metrics.json"); in) m = nlohmann::json::parse(in, nullptr, false);
        const nlohmann::json *x = lookup_metric(m, o.metric);
        const double got = x && x->is_number() ? x->get<double>() : NAN;
        std::printf("  %s = %-10s %s = %g\n", o.param.c_str(), value, o.metric.c_str(), got);
        return got;
    };
    std::printf("search %s: %s in [%g, %g] for %s = %g\n", o.case_path.c_str(), o.param.c_str(), o.lo, o.hi, o.metric.c_str(), o.target);
    double f_lo = measure(o.lo, 0), f_hi = measure(o.hi, 1);
    if (!std::isfinite(f_lo) || !std::isfinite(f_hi) || (f_lo - o.target) * (f_hi - o.target) > 0) {
        std::printf("the target is not bracketed by the range (or the metric is not measured at its ends)\n");
        return kFail;
    }
    double a = o.lo, b = o.hi, fa = f_lo;
    for (int k = 0; k < o.iterations; ++k) {
        const double mid = 0.5 * (a + b);
        const double fm = measure(mid, k + 2);
        if (!std::isfinite(fm)) { std::printf("the metric is not measured at %s = %g\n", o.param.c_str(), mid); return kFail; }
        if ((fa - o.target) * (fm - o.target) <= 0) b = mid;
        else { a = mid; fa = fm; }
    }
    std::printf("found: %s = %.6g (bracket [%.6g, %.6g]); bundles in %s\n", o.param.c_str(), 0.5 * (a + b), a, b, o.out.c_str());
    return kPass;
}

}  // namespace

void add_suite_commands(CLI::App &hil, Action &chosen) {
    auto suite = std::make_shared<SuiteOptions>();
    CLI::App *cmd = add_command(hil, "suite", "every case under DIR in parallel, with progress: OUT/suite.json, OUT/junit.xml",
                                kSuiteDetails);
    cmd->add_option("DIR", suite->dir, "the folder of cases")->check(folder_of_cases());
    cmd->add_option("--suite", suite->dir, "DIR, as gate takes it")->type_name("DIR")->check(folder_of_cases());
    add_suite_options(*cmd, *suite, "out/suite");
    cmd->callback([&chosen, suite] {
        if (suite->dir.empty()) throw CLI::RequiredError("DIR");
        chosen = [suite] { return cmd_suite(*suite); };
    });

    auto gate = std::make_shared<SuiteOptions>();
    cmd = add_command(hil, "gate", "the release gate: every case on IMAGE; OUT/gate.md: its SHA-256, each verdict, the margins",
                      kGateDetails);
    cmd->add_option("IMAGE", gate->image, "the firmware image (ELF, Intel HEX or raw binary)")->required();
    cmd->add_option("--suite", gate->dir, "the folder of cases")->type_name("DIR")->required()->check(folder_of_cases());
    add_suite_options(*cmd, *gate, "out/gate");
    cmd->add_flag("--allow-unsealed", gate->allow_unsealed, "an image without a trailer is reported, not failed");
    cmd->add_option("--coverage-criteria", gate->coverage_criteria,
                    "coverage limits on the suite's merged coverage (a YAML file holding\n"
                    "coverage: {lines_pct: {min: P}, files: ..., functions: ...}, as a case's\n"
                    "criterion); implies --coverage; a limit not met fails the gate")
        ->type_name("FILE")
        ->check(CLI::ExistingFile);
    when_chosen(cmd, chosen, [gate] { return cmd_gate(*gate); });

    auto merge = std::make_shared<std::pair<std::string, std::vector<std::string>>>();
    cmd = add_command(hil, "merge", "join the results of suite or gate shards",
                      "Joins the shards of one `hil suite` or `hil gate` run (--shard i/n) into DIR (suite.json,\n"
                      "junit.xml, and for a gate gate.json and gate.md). Shards run with --coverage: the cases'\n"
                      "coverage merged into DIR (coverage.info, coverage.json, coverage_html/, profiles) and the\n"
                      "gate's --coverage-criteria judged on it. Exit 0 only if every case of every shard passed\n"
                      "(and every coverage criterion). A harness error (2): a shard missing or given twice, shards\n"
                      "of another suite, image or coverage setting, a case missing from its slice, a verdict that\n"
                      "its bundle does not back, a case's coverage.json missing or malformed.");
    cmd->add_option("SHARD_DIR", merge->second, "the shards' --out folders")->required();
    add_out(*cmd, merge->first, "DIR", "the merged results' folder")->required();
    when_chosen(cmd, chosen, [merge] { return cmd_merge(merge->first, merge->second); });

    auto sweep = std::make_shared<std::pair<std::string, std::string>>("", "out/sweep");
    cmd = add_command(hil, "sweep", "the case at 32, 64, 128 and 256 ns per instruction: the slowest that holds the deadline",
                      "Runs the case with a guest instruction costing 32 ns (the nominal 48 MHz Cortex-M0), 64,\n"
                      "128 and 256 ns, and reports the slowest setting at which the deadline holds (no missed\n"
                      "period, worst sample-to-actuation latency <= 5 ms); exit 0 if the nominal setting holds it.");
    add_case(*cmd, sweep->first);
    add_out(*cmd, sweep->second, "DIR", "a bundle per setting, OUT/ns<N> (default out/sweep)");
    when_chosen(cmd, chosen, [sweep] { return cmd_sweep(sweep->first, sweep->second); });

    auto search = std::make_shared<SearchOptions>();
    cmd = add_command(hil, "search", "bisect a firmware parameter until a metric meets a target (Fig. 8's equal-overshoot PD)",
                      "Bisects the firmware parameter NAME in [LO, HI] until the metric KEY (metrics.json, dots\n"
                      "for nested) meets V; the metric must be monotone in NAME over the range. Prints every run\n"
                      "and the value found.");
    add_case(*cmd, search->case_path);
    cmd->add_option("--param", search->param, "the firmware parameter to vary")->type_name("NAME")->required();
    cmd->add_option("--metric", search->metric, "the metric to meet the target")->type_name("KEY")->required();
    cmd->add_option("--target", search->target, "the metric's target value")->type_name("V")->required()->check(finite_number());
    cmd->add_option_function<std::pair<double, double>>(
           "--range",
           [search](const std::pair<double, double> &range) {
               if (!(range.second > range.first)) {
                   char text[64];
                   std::snprintf(text, sizeof text, "%g %g: LO must be below HI", range.first, range.second);
                   throw CLI::ValidationError("--range", text);
               }
               std::tie(search->lo, search->hi) = range;
           },
           "the parameter's bracket")
        ->type_name("LO HI")
        ->required()
        ->check(finite_number());
    cmd->add_option("--iterations", search->iterations, "bisection steps, 1..30 (default 10)")->type_name("N")->check(integer_in(1, 30));
    add_out(*cmd, search->out, "DIR", "a bundle per run, OUT/run<k> (default out/search)");
    when_chosen(cmd, chosen, [search] { return cmd_search(*search); });
}

}  // namespace hil
