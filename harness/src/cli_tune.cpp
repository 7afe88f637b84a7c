// SPDX-License-Identifier: MIT
// hil tune: firmware parameters searched for the smallest value of one metric under bounds
// on others, each evaluation its own `hil run` (as hil sweep and search), by NLopt's COBYLA
// (Powell 1994: derivative-free, linear models on a simplex in a trust region, inequality
// constraints handled directly, bounds respected at every step).
//
// Parallel by multi-start. COBYLA is sequential: each step needs the result of the one
// before. So `--starts S` optimisers run side by side, start 0 from the case's own
// parameters and the others from seeded random points of the box, and their runs go `--jobs`
// at a time. Multi-start rather than batches of one optimiser: it keeps COBYLA as it is, and
// a settling time is a rough, stepwise function of the gains, on which one local search
// often stops in the first basin it finds. Each start's path depends only on its own runs'
// metrics, which depend only on the firmware, the case and the parameters (the bench is
// deterministic), so every file tune writes is the same whatever --jobs and whatever order
// the runs finish in.
#include "cli_tune.hpp"

#include <fcntl.h>
#include <nlopt.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "board_file.hpp"
#include "case_file.hpp"
#include "children.hpp"
#include "cli_options.hpp"
#include "evaluate.hpp"
#include "params.hpp"
#include "plot.hpp"
#include "runner.hpp"

namespace fs = std::filesystem;

namespace hil {

namespace {

constexpr unsigned kMaxEvaluations = 5000;
constexpr unsigned kMaxStarts = 64;
constexpr size_t kMaxVary = 16;
constexpr double kInitialStep = 0.25;  // of each parameter's range: COBYLA's first simplex
constexpr double kStepTolerance = 1e-4;  // of each range: steps this small end a start
constexpr size_t kHeatCells = 80;        // per side of the heat map

// The whole text as a finite number.
bool finite_text(const std::string &text, double &v) {
    char *end = nullptr;
    v = std::strtod(text.c_str(), &end);
    return !text.empty() && end && *end == '\0' && std::isfinite(v);
}

}  // namespace

std::string TuneConstraint::text() const {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", bound);
    return metric + (at_most ? "<=" : ">=") + b;
}

std::string parse_vary(const std::string &text, TuneVary &v) {
    const size_t eq = text.find('='), dots = text.find("..");
    if (eq == std::string::npos || dots == std::string::npos || dots < eq) return text + " is not NAME=LO..HI";
    v.name = text.substr(0, eq);
    v.lo_text = text.substr(eq + 1, dots - eq - 1);
    v.hi_text = text.substr(dots + 2);
    const hlink::ParamSpec *spec = hlink::param_spec(v.name.c_str());
    if (!spec) return text + ": unknown firmware parameter '" + v.name + "' (the names: firmware/LINK.md)";
    if (!finite_text(v.lo_text, v.lo)) return text + ": LO '" + v.lo_text + "' is not a finite number";
    if (!finite_text(v.hi_text, v.hi)) return text + ": HI '" + v.hi_text + "' is not a finite number";
    if (!(v.lo < v.hi)) return text + ": LO must be below HI";
    if (!hlink::param_in_range(*spec, static_cast<float>(v.lo)) || !hlink::param_in_range(*spec, static_cast<float>(v.hi))) {
        char b[96];
        std::snprintf(b, sizeof b, ": outside %s's range [%g, %g] %s", v.name.c_str(), spec->min, spec->max, spec->unit);
        return text + b;
    }
    return "";
}

std::string check_tune_metric(const std::string &metric) {
    static const std::set<std::string> not_numbers = {"console", "events", "coverage"};
    const auto &known = criterion_metrics();
    const bool firmware_param = metric.rfind("firmware.param.", 0) == 0 && hlink::param_spec(metric.substr(15).c_str());
    if (firmware_param || (std::find(known.begin(), known.end(), metric) != known.end() && !not_numbers.count(metric))) return "";
    std::string list;
    for (const auto &m : known)
        if (!not_numbers.count(m)) list += (list.empty() ? "" : ", ") + m;
    return "unknown metric '" + metric + "' (known: " + list + ", firmware.param.NAME)";
}

std::string parse_constraint(const std::string &text, TuneConstraint &c) {
    size_t op = text.find("<=");
    c.at_most = op != std::string::npos;
    if (!c.at_most) op = text.find(">=");
    if (op == std::string::npos) return text + " is not METRIC<=X or METRIC>=X";
    c.metric = text.substr(0, op);
    if (const std::string why = check_tune_metric(c.metric); !why.empty()) return text + ": " + why;
    if (!finite_text(text.substr(op + 2), c.bound)) return text + ": the bound '" + text.substr(op + 2) + "' is not a finite number";
    return "";
}

namespace {

struct TuneOptions {
    std::string case_path, out = "out/tune";
    std::vector<TuneVary> vary;
    std::string minimize;
    std::vector<TuneConstraint> constraints;
    unsigned evaluations = 40, starts = 4;
    unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
    uint64_t seed = 1;
    double unmeasured = 1000;
    bool keep_bundles = false;
};

// One evaluation: a point of the box, its run's exit status and the metrics tune reads.
struct Evaluation {
    unsigned start = 0, k = 0;       // the start it belongs to, and its number there (0 first)
    std::vector<std::string> text;   // the parameters as the run got them (--param NAME=TEXT)
    std::vector<double> x;           // the same as numbers
    int code = kHarnessError;        // hil run's exit status
    std::vector<double> metrics;     // the minimised metric, then each constraint's; NaN: not measured
    bool feasible = false;           // the run completed, every metric is measured, every bound holds
    double objective = 0;            // what the optimiser saw (--unmeasured where there is no value)
    std::vector<double> slack;       // each constraint as COBYLA takes it: <= 0 holds
};

// At most `n` runs at a time, over every start.
class Slots {
  public:
    explicit Slots(unsigned n) : free_(n) {}
    void acquire() {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [this] { return free_ > 0; });
        --free_;
    }
    void release() {
        {
            std::lock_guard<std::mutex> lock(m_);
            ++free_;
        }
        cv_.notify_one();
    }

  private:
    std::mutex m_;
    std::condition_variable cv_;
    unsigned free_;
};

// `hil run` as a child, its output into `log`; its exit status (2 if it did not exit).
int run_child(const std::vector<std::string> &args, const std::string &log) {
    std::vector<std::string> a = args;
    std::vector<char *> argv;
    for (auto &s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return kHarnessError;
    const pid_t parent = getpid();
    // Between fork and exec only async-signal-safe calls: the other threads may hold any lock.
    const pid_t pid = fork();
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGTERM);  // tune killed outright: its runs stop too
        if (getppid() != parent) _exit(kHarnessError);
        dup2(fd, 1);
        dup2(fd, 2);
        execv(argv[0], argv.data());
        _exit(kHarnessError);
    }
    close(fd);
    if (pid < 0) return kHarnessError;
    track_child(pid);
    int status = 0;
    pid_t got;
    while ((got = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    untrack_child(pid);
    return got == pid && WIFEXITED(status) ? WEXITSTATUS(status) : kHarnessError;
}

std::string number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

class Tuner {
  public:
    Tuner(const TuneOptions &o, const Case &c, std::string out) : o_(o), case_(c), out_(std::move(out)), slots_(o.jobs) {
        self_ = fs::read_symlink("/proc/self/exe").string();
        metrics_.push_back(o.minimize);
        for (const auto &k : o.constraints) metrics_.push_back(k.metric);
    }
    const std::vector<std::string> &metric_names() const { return metrics_; }

    // The point at u (each coordinate in [0, 1] of its range) as the run gets it: six digits,
    // inside the box (a corner keeps the digits it was given).
    void point(const double *u, Evaluation &e) const {
        for (size_t i = 0; i < o_.vary.size(); ++i) {
            const TuneVary &v = o_.vary[i];
            const double x = v.lo + std::clamp(u[i], 0.0, 1.0) * (v.hi - v.lo);
            char b[32];
            std::snprintf(b, sizeof b, "%.6g", x);
            std::string t = b;
            const double back = std::strtod(b, nullptr);
            if (back <= v.lo) t = v.lo_text;
            if (back >= v.hi) t = v.hi_text;
            e.text.push_back(t);
            e.x.push_back(std::strtod(t.c_str(), nullptr));
        }
    }

    // Runs the case at e's point into OUT/runs/s<start>_e<k> and reads its metrics.
    void evaluate(Evaluation &e) {
        const std::string bundle = out_ + "/runs/s" + std::to_string(e.start) + "_e" + std::to_string(e.k);
        std::error_code ec;
        fs::create_directories(bundle, ec);
        std::vector<std::string> args = {self_, "run", o_.case_path, "--out", bundle, "--quiet"};
        for (size_t i = 0; i < o_.vary.size(); ++i) args.insert(args.end(), {"--param", o_.vary[i].name + "=" + e.text[i]});
        slots_.acquire();
        e.code = ec ? kHarnessError : run_child(args, bundle + "/hil.log");
        slots_.release();
        nlohmann::json m = nlohmann::json::object();
        if (std::ifstream in(bundle + "/metrics.json"); in && e.code != kHarnessError) m = nlohmann::json::parse(in, nullptr, false);
        e.feasible = e.code != kHarnessError;
        for (const auto &name : metrics_) {
            const nlohmann::json *x = m.is_object() ? lookup_metric(m, name) : nullptr;
            e.metrics.push_back(x && x->is_number() ? x->get<double>() : NAN);
            e.feasible = e.feasible && std::isfinite(e.metrics.back());
        }
        e.objective = std::isfinite(e.metrics[0]) ? e.metrics[0] : o_.unmeasured;
        for (size_t i = 0; i < o_.constraints.size(); ++i) {
            const TuneConstraint &k = o_.constraints[i];
            const double v = e.metrics[i + 1];
            e.slack.push_back(std::isfinite(v) ? (k.at_most ? v - k.bound : k.bound - v) : o_.unmeasured);
            e.feasible = e.feasible && e.slack.back() <= 0;
        }
        if (!o_.keep_bundles)  // what the tables need stays; best.yaml reruns the best in full
            for (const auto &f : fs::directory_iterator(bundle, ec)) {
                const std::string name = f.path().filename().string();
                if (name != "metrics.json" && name != "verdict.json" && name != "hil.log") fs::remove_all(f.path(), ec);
            }
        report(e);
    }

  private:
    void report(const Evaluation &e) {
        std::lock_guard<std::mutex> lock(print_);
        std::string line = "[" + std::to_string(++done_) + "/" + std::to_string(o_.evaluations) + "] start " + std::to_string(e.start) +
                           " #" + std::to_string(e.k) + " ";
        for (size_t i = 0; i < o_.vary.size(); ++i) line += " " + o_.vary[i].name + "=" + e.text[i];
        line += "  ";
        for (size_t i = 0; i < metrics_.size(); ++i)
            line += " " + metrics_[i] + " " + (std::isfinite(e.metrics[i]) ? number(e.metrics[i]) : std::string("-"));
        line += e.code == kHarnessError ? "  harness error (see its hil.log)" : e.feasible ? "  feasible" : "  infeasible";
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    }

    const TuneOptions &o_;
    const Case &case_;
    std::string out_, self_;
    std::vector<std::string> metrics_;
    Slots slots_;
    std::mutex print_;
    unsigned done_ = 0;
};

// One COBYLA from one starting point, with at most `budget` runs: a point it asks for again
// (the constraints are asked at the objective's point) is not run again.
class Start {
  public:
    Start(Tuner &t, const TuneOptions &o, unsigned index, std::vector<double> u0, unsigned budget)
        : t_(t), o_(o), index_(index), u0_(std::move(u0)), budget_(budget) {}

    void optimise() {
        const unsigned n = static_cast<unsigned>(o_.vary.size());
        nlopt_opt opt = nlopt_create(NLOPT_LN_COBYLA, n);
        opt_ = opt;
        nlopt_set_lower_bounds1(opt, 0.0);
        nlopt_set_upper_bounds1(opt, 1.0);
        nlopt_set_min_objective(opt, &Start::objective, this);
        refs_.resize(o_.constraints.size());
        for (size_t i = 0; i < refs_.size(); ++i) {
            refs_[i] = {this, i};
            nlopt_add_inequality_constraint(opt, &Start::constraint, &refs_[i], 0.0);
        }
        nlopt_set_maxeval(opt, static_cast<int>(4 * budget_ + 8));  // the runs are counted here, a cached point is free
        nlopt_set_xtol_abs1(opt, kStepTolerance);
        nlopt_set_initial_step1(opt, kInitialStep);
        std::vector<double> u = u0_;
        double f = 0;
        result_ = nlopt_optimize(opt, u.data(), &f);
        nlopt_destroy(opt);
    }
    const std::vector<Evaluation> &evaluations() const { return evals_; }
    unsigned index() const { return index_; }
    const char *stopped() const {
        if (budget_stop_) return "its share of the evaluations used";
        switch (result_) {
        case NLOPT_XTOL_REACHED: return "steps below the tolerance";
        case NLOPT_MAXEVAL_REACHED: return "the optimiser's evaluation limit";
        case NLOPT_ROUNDOFF_LIMITED: return "round-off limited";
        case NLOPT_SUCCESS: case NLOPT_FTOL_REACHED: return "converged";
        default: return result_ < 0 ? "the optimiser failed" : "stopped";
        }
    }

  private:
    struct ConstraintRef {
        Start *start;
        size_t i;
    };

    const Evaluation &at(const double *u) {
        Evaluation e;
        e.start = index_;
        t_.point(u, e);
        if (const auto it = seen_.find(e.text); it != seen_.end()) return evals_[it->second];
        if (evals_.size() >= budget_) {  // the next run would overspend: stop here
            budget_stop_ = true;
            nlopt_force_stop(opt_);
            return evals_.back();
        }
        e.k = static_cast<unsigned>(evals_.size());
        t_.evaluate(e);
        seen_[e.text] = evals_.size();
        evals_.push_back(std::move(e));
        return evals_.back();
    }
    static double objective(unsigned, const double *u, double *, void *data) { return static_cast<Start *>(data)->at(u).objective; }
    static double constraint(unsigned, const double *u, double *, void *data) {
        const auto *r = static_cast<ConstraintRef *>(data);
        return r->start->at(u).slack[r->i];
    }

    Tuner &t_;
    const TuneOptions &o_;
    unsigned index_;
    std::vector<double> u0_;
    unsigned budget_;
    nlopt_opt opt_ = nullptr;
    nlopt_result result_ = NLOPT_SUCCESS;
    bool budget_stop_ = false;
    std::vector<ConstraintRef> refs_;
    std::map<std::vector<std::string>, size_t> seen_;
    std::vector<Evaluation> evals_;
};

// Start 0 from the case's own values (its params, else the firmware's defaults), where they
// lie in the box; the others from points drawn from the seed, uniform in the box.
std::vector<std::vector<double>> starting_points(const TuneOptions &o, const Case &c) {
    std::vector<std::vector<double>> u(o.starts, std::vector<double>(o.vary.size(), 0.5));
    for (size_t i = 0; i < o.vary.size(); ++i) {
        const TuneVary &v = o.vary[i];
        const auto it = c.params.find(v.name);
        const double x = it != c.params.end() ? it->second : hlink::param_spec(v.name.c_str())->default_value;
        if (x >= v.lo && x <= v.hi) u[0][i] = (x - v.lo) / (v.hi - v.lo);
    }
    std::mt19937_64 rng(o.seed);  // fixed by the C++ standard: the same draws on every machine
    for (unsigned s = 1; s < o.starts; ++s)
        for (auto &ui : u[s]) ui = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return u;
}

// The best feasible evaluation (the smallest metric; the first of equals), or -1.
long best_of(const std::vector<Evaluation> &all) {
    long best = -1;
    for (size_t i = 0; i < all.size(); ++i)
        if (all[i].feasible && (best < 0 || all[i].metrics[0] < all[static_cast<size_t>(best)].metrics[0])) best = static_cast<long>(i);
    return best;
}

void write_csv(const std::string &file, const TuneOptions &o, const std::vector<std::string> &metrics, const std::vector<Evaluation> &all) {
    std::ofstream csv(file);
    csv << "index,start,evaluation";
    for (const auto &v : o.vary) csv << "," << v.name;
    for (const auto &m : metrics) csv << "," << m;
    csv << ",exit,feasible\n";
    for (size_t i = 0; i < all.size(); ++i) {
        const Evaluation &e = all[i];
        csv << i << "," << e.start << "," << e.k;
        for (const auto &t : e.text) csv << "," << t;
        for (const double m : e.metrics) csv << "," << (std::isfinite(m) ? number(m) : "");
        csv << "," << e.code << "," << (e.feasible ? 1 : 0) << "\n";
    }
    if (!csv) throw InputError(file + ": cannot write");
}

const char *kPalette[] = {"#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb", "#000000"};

// Per start: every measured value of the metric, and the best feasible one so far.
std::string convergence_svg(const TuneOptions &o, const std::vector<Evaluation> &all) {
    Panel every{"every evaluation", o.minimize + " (measured)", {}};
    Panel best{"best feasible so far", o.minimize, {}};
    for (unsigned s = 0; s < o.starts; ++s) {
        Series a{"start " + std::to_string(s), kPalette[s % 8], {}, {}}, b = a;
        double so_far = INFINITY;
        for (const auto &e : all) {
            if (e.start != s) continue;
            if (std::isfinite(e.metrics[0])) a.x.push_back(e.k + 1), a.y.push_back(e.metrics[0]);
            if (e.feasible) so_far = std::min(so_far, e.metrics[0]);
            if (std::isfinite(so_far)) b.x.push_back(e.k + 1), b.y.push_back(so_far);
        }
        if (!a.x.empty()) every.series.push_back(a);
        if (!b.x.empty()) best.series.push_back(b);
    }
    std::string bounds;
    for (const auto &k : o.constraints) bounds += (bounds.empty() ? " subject to " : ", ") + k.text();
    return svg_line_panels("hil tune: minimize " + o.minimize + bounds, "evaluation of the start", {every, best});
}

// Two parameters: each cell of the box coloured by the metric of the evaluation nearest to it
// (in units of each range), the boundary where the nearest evaluation's feasibility changes.
std::string heat_map_svg(const TuneOptions &o, const std::vector<Evaluation> &all, long best) {
    HeatMap m;
    const TuneVary &vx = o.vary[0], &vy = o.vary[1];
    m.x0 = vx.lo, m.x1 = vx.hi, m.y0 = vy.lo, m.y1 = vy.hi, m.nx = m.ny = kHeatCells;
    m.x_label = vx.name, m.y_label = vy.name, m.value_label = o.minimize;
    std::string bounds;
    for (const auto &k : o.constraints) bounds += (bounds.empty() ? "" : ", ") + k.text();
    m.title = o.minimize + " of the nearest evaluation";
    m.boundary_label = "dashed: where the nearest evaluation turns " + std::string(bounds.empty() ? "measured" : "feasible (" + bounds + ")") +
                       "; filled circles feasible, hollow not; large: the best";
    std::vector<size_t> nearest(kHeatCells * kHeatCells);
    for (size_t j = 0; j < kHeatCells; ++j)
        for (size_t i = 0; i < kHeatCells; ++i) {
            const double u = (i + 0.5) / kHeatCells, w = (j + 0.5) / kHeatCells;
            double d_best = INFINITY;
            size_t at = 0;
            for (size_t k = 0; k < all.size(); ++k) {
                const double du = (all[k].x[0] - vx.lo) / (vx.hi - vx.lo) - u, dw = (all[k].x[1] - vy.lo) / (vy.hi - vy.lo) - w;
                if (du * du + dw * dw < d_best) d_best = du * du + dw * dw, at = k;
            }
            nearest[j * kHeatCells + i] = at;
            m.cells.push_back(all[at].metrics[0]);
        }
    const double cx = (vx.hi - vx.lo) / kHeatCells, cy = (vy.hi - vy.lo) / kHeatCells;
    for (size_t j = 0; j < kHeatCells; ++j)
        for (size_t i = 0; i < kHeatCells; ++i) {
            const bool here = all[nearest[j * kHeatCells + i]].feasible;
            if (i + 1 < kHeatCells && all[nearest[j * kHeatCells + i + 1]].feasible != here)
                m.boundary.push_back({vx.lo + (i + 1) * cx, vy.lo + j * cy, vx.lo + (i + 1) * cx, vy.lo + (j + 1) * cy});
            if (j + 1 < kHeatCells && all[nearest[(j + 1) * kHeatCells + i]].feasible != here)
                m.boundary.push_back({vx.lo + i * cx, vy.lo + (j + 1) * cy, vx.lo + (i + 1) * cx, vy.lo + (j + 1) * cy});
        }
    for (size_t k = 0; k < all.size(); ++k)
        m.marks.push_back({all[k].x[0], all[k].x[1], all[k].feasible, static_cast<long>(k) == best,
                           "#" + std::to_string(k) + " " + vx.name + "=" + all[k].text[0] + " " + vy.name + "=" + all[k].text[1] + " " +
                               o.minimize + " " + (std::isfinite(all[k].metrics[0]) ? number(all[k].metrics[0]) : "-")});
    return svg_heat_map(m);
}

// A path the case names, as best.yaml in `out` names it: relative paths rebased from the
// case's folder to out's.
std::string rebased(const std::string &value, const std::string &case_path, const std::string &out) {
    const fs::path p(value);
    if (p.is_absolute()) return value;
    const fs::path abs = (fs::absolute(case_path).parent_path() / p).lexically_normal();
    const fs::path rel = abs.lexically_relative(out);
    return rel.empty() ? abs.string() : rel.string();
}

// The case file with the best point's parameters: `hil run OUT/best.yaml` runs what it ran.
std::string best_case_text(const TuneOptions &o, const Case &c, const Evaluation &best, const std::string &out,
                           const std::vector<std::string> &metrics, size_t evaluations) {
    YAML::Node root = YAML::Load(read_small_file(o.case_path));
    for (size_t i = 0; i < o.vary.size(); ++i) root["params"][o.vary[i].name] = best.text[i];
    if (c.name.size() + 5 <= 100) root["name"] = c.name + "_best";
    if (root["description"] && root["description"].IsScalar()) root["description"] = "hil tune's best of: " + root["description"].Scalar();
    for (const char *key : {"image", "params_file", "rig", "board"}) {
        const YAML::Node n = root[key];
        if (!n || !n.IsScalar()) continue;
        const std::string v = n.Scalar();
        if ((std::string(key) == "rig" || std::string(key) == "board") && is_preset_name(v)) continue;
        root[key] = rebased(v, o.case_path, out);
    }
    YAML::Emitter em;
    em << root;
    std::ostringstream text;
    text << "# hil tune: the best of " << evaluations << " evaluations of " << o.case_path << " (NLopt COBYLA, " << o.starts
         << " starts, seed " << o.seed << "):\n# minimize " << o.minimize;
    for (const auto &k : o.constraints) text << ", subject to " << k.text();
    text << "; varied";
    for (const auto &v : o.vary) text << " " << v.name << " in [" << v.lo_text << ", " << v.hi_text << "]";
    text << "\n# its metrics:";
    for (size_t i = 0; i < metrics.size(); ++i) text << " " << metrics[i] << " " << number(best.metrics[i]);
    text << "\n" << em.c_str() << "\n";
    return text.str();
}

nlohmann::json evaluation_json(const TuneOptions &o, const std::vector<std::string> &metrics, const Evaluation &e, size_t index) {
    nlohmann::json params = nlohmann::json::object(), m = nlohmann::json::object();
    for (size_t i = 0; i < o.vary.size(); ++i) params[o.vary[i].name] = e.x[i];
    for (size_t i = 0; i < metrics.size(); ++i) m[metrics[i]] = std::isfinite(e.metrics[i]) ? nlohmann::json(e.metrics[i]) : nlohmann::json();
    return {{"index", index}, {"start", e.start}, {"evaluation", e.k}, {"params", params}, {"metrics", m}, {"feasible", e.feasible},
            {"exit", e.code}};
}

std::string nlopt_version_text() {
    int major = 0, minor = 0, bugfix = 0;
    nlopt_version(&major, &minor, &bugfix);
    return "NLopt " + std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix) + " COBYLA (NLOPT_LN_COBYLA)";
}

int cmd_tune(const TuneOptions &o) {
    const Installation inst = Installation::locate();
    Case c;
    try {
        c = load_case(o.case_path, inst.rigs_dir);
    } catch (const InputError &e) {
        std::fprintf(stderr, "hil tune: bad case: %s\n", e.what());
        return kHarnessError;
    }
    std::error_code ec;
    fs::create_directories(o.out + "/runs", ec);
    if (ec) {
        std::fprintf(stderr, "hil tune: cannot create %s: %s\n", o.out.c_str(), ec.message().c_str());
        return kHarnessError;
    }
    const std::string out = fs::absolute(o.out).lexically_normal().string();
    fs::remove_all(out + "/runs", ec);  // no bundle of an earlier tune mixes with this one's
    stop_children_on_signals(SIGTERM);  // each hil run then stops its own emulator
    const std::string optimiser = nlopt_version_text();
    std::string bounds;
    for (const auto &k : o.constraints) bounds += " subject to " + k.text();
    std::printf("tune %s: minimize %s%s over %zu parameters; %u evaluations, %u starts of %s, seed %llu, %u jobs\n",
                o.case_path.c_str(), o.minimize.c_str(), bounds.c_str(), o.vary.size(), o.evaluations, o.starts, optimiser.c_str(),
                static_cast<unsigned long long>(o.seed), o.jobs);
    const auto wall0 = std::chrono::steady_clock::now();
    Tuner tuner(o, c, out);
    const std::vector<std::vector<double>> u0 = starting_points(o, c);
    std::vector<std::unique_ptr<Start>> starts;
    for (unsigned s = 0; s < o.starts; ++s)
        starts.push_back(std::make_unique<Start>(tuner, o, s, u0[s], o.evaluations / o.starts + (s < o.evaluations % o.starts)));
    {
        std::vector<std::thread> threads;
        for (auto &s : starts) threads.emplace_back([&s] { s->optimise(); });
        for (auto &t : threads) t.join();
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::vector<Evaluation> all;
    for (const auto &s : starts) all.insert(all.end(), s->evaluations().begin(), s->evaluations().end());
    const std::vector<std::string> &metrics = tuner.metric_names();
    const long best = best_of(all);
    size_t feasible = 0, failed = 0;
    for (const auto &e : all) feasible += e.feasible, failed += e.code == kHarnessError;

    nlohmann::json summary = {{"case", o.case_path}, {"optimiser", optimiser}, {"minimize", o.minimize},
                              {"subject_to", nlohmann::json::array()}, {"vary", nlohmann::json::array()}, {"starts", o.starts},
                              {"seed", o.seed}, {"budget", o.evaluations}, {"evaluations", all.size()}, {"feasible", feasible},
                              {"harness_errors", failed}, {"unmeasured_counts_as", o.unmeasured}, {"start_runs", nlohmann::json::array()}};
    for (const auto &k : o.constraints) summary["subject_to"].push_back(k.text());
    for (const auto &v : o.vary) summary["vary"].push_back({{"name", v.name}, {"lo", v.lo}, {"hi", v.hi}});
    for (const auto &s : starts) summary["start_runs"].push_back({{"start", s->index()}, {"evaluations", s->evaluations().size()}, {"stopped", s->stopped()}});
    if (!all.empty()) summary["start_point"] = evaluation_json(o, metrics, all.front(), 0);
    summary["best"] = best >= 0 ? evaluation_json(o, metrics, all[static_cast<size_t>(best)], static_cast<size_t>(best)) : nlohmann::json();
    try {
        write_csv(out + "/evaluations.csv", o, metrics, all);
        std::ofstream(out + "/tune.json") << summary.dump(2) << "\n";
        std::ofstream(out + "/convergence.svg") << convergence_svg(o, all);
        if (o.vary.size() == 2 && !all.empty()) std::ofstream(out + "/heatmap.svg") << heat_map_svg(o, all, best);
        else fs::remove(out + "/heatmap.svg", ec);
        fs::remove(out + "/best.yaml", ec);
        if (best >= 0) {
            std::ofstream y(out + "/best.yaml");
            y << best_case_text(o, c, all[static_cast<size_t>(best)], out, metrics, all.size());
            if (!y) throw InputError(out + "/best.yaml: cannot write");
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "hil tune: %s\n", e.what());
        return kHarnessError;
    }
    std::printf("tune: %zu evaluations in %.1f s wall (%.3f evaluations/s on %u jobs), %zu feasible, %zu harness errors; %s/evaluations.csv\n",
                all.size(), wall_s, wall_s > 0 ? all.size() / wall_s : 0.0, o.jobs, feasible, failed, out.c_str());
    if (failed == all.size()) {
        std::fprintf(stderr, "hil tune: every run failed (harness error): see %s/runs/*/hil.log\n", out.c_str());
        return kHarnessError;
    }
    const Evaluation &first = all.front();
    std::printf("start point (start 0 #0): %s = %s%s\n", o.minimize.c_str(), std::isfinite(first.metrics[0]) ? number(first.metrics[0]).c_str() : "-",
                first.feasible ? "" : " (infeasible)");
    if (best < 0) {
        std::printf("no evaluation met every bound; nothing to write as best.yaml\n");
        return kFail;
    }
    const Evaluation &b = all[static_cast<size_t>(best)];
    std::string line;
    for (size_t i = 0; i < o.vary.size(); ++i) line += " " + o.vary[i].name + "=" + b.text[i];
    for (size_t i = 0; i < metrics.size(); ++i) line += (i ? ", " : ": ") + metrics[i] + " " + number(b.metrics[i]);
    std::printf("best: #%ld (start %u #%u)%s\n", best, b.start, b.k, line.c_str());
    // The best case run again in full: its bundle for the report, and proof that it reproduces.
    const std::string rerun = out + "/best";
    fs::create_directories(rerun, ec);
    const int code = run_child({fs::read_symlink("/proc/self/exe").string(), "run", out + "/best.yaml", "--out", rerun, "--quiet"},
                               rerun + "/hil.log");
    nlohmann::json m = nlohmann::json::object();
    if (std::ifstream in(rerun + "/metrics.json"); in) m = nlohmann::json::parse(in, nullptr, false);
    for (size_t i = 0; i < metrics.size(); ++i) {
        const nlohmann::json *x = m.is_object() ? lookup_metric(m, metrics[i]) : nullptr;
        if (code == kHarnessError || !x || !x->is_number() || x->get<double>() != b.metrics[i]) {
            std::fprintf(stderr, "hil tune: %s/best.yaml does not reproduce its run (%s %s, rerun %s); see %s/hil.log\n", out.c_str(),
                         metrics[i].c_str(), number(b.metrics[i]).c_str(), x && x->is_number() ? number(x->get<double>()).c_str() : "-",
                         rerun.c_str());
            return kHarnessError;
        }
    }
    std::printf("best case: %s/best.yaml (rerun into %s: the same metrics)\n", out.c_str(), rerun.c_str());
    return kPass;
}

const char *kTuneDetails =
    "Runs the case many times, each a `hil run` with the --vary parameters set by --param, and\n"
    "searches their box for the smallest value of the --minimize metric among runs that meet\n"
    "every --subject-to bound. The optimiser is NLopt's COBYLA (derivative-free; constraints\n"
    "handled as constraints), started --starts times: start 0 at the case's own parameters,\n"
    "the others at points drawn from --seed. The starts run side by side and their runs --jobs\n"
    "at a time; --evaluations is shared among them (so use --starts >= --jobs). A run that fails\n"
    "(harness error) or does not measure a metric is infeasible; the optimiser sees --unmeasured.\n"
    "\n"
    "Writes OUT/evaluations.csv (every run: index, start, parameters, metrics, exit, feasible),\n"
    "OUT/tune.json, OUT/best.yaml (the best run as a case: `hil run OUT/best.yaml` runs it again;\n"
    "tune does, into OUT/best, and checks its metrics), OUT/convergence.svg and, for two\n"
    "parameters, OUT/heatmap.svg. The same case, options and seed give the same files whatever\n"
    "--jobs is. Exit 0 a feasible run found, 1 none, 2 a bad case, every run failed, or the best\n"
    "did not reproduce.";

}  // namespace

void add_tune_command(CLI::App &hil, Action &chosen) {
    auto o = std::make_shared<TuneOptions>();
    auto vary_text = std::make_shared<std::vector<std::string>>();
    auto bound_text = std::make_shared<std::vector<std::string>>();
    CLI::App *cmd = add_command(hil, "tune", "search firmware parameters for the smallest metric under bounds (NLopt COBYLA)",
                                kTuneDetails);
    add_case(*cmd, o->case_path);
    cmd->add_option("--vary", *vary_text, "a firmware parameter and its range, LO < HI inside the\nparameter's own (firmware/LINK.md); repeatable")
        ->type_name("NAME=LO..HI")
        ->required()
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->check(CLI::Validator([](std::string &t) { TuneVary v; return parse_vary(t, v); }, "", "vary"));
    cmd->add_option("--minimize", o->minimize, "the metric to make smallest (a criterion's metric, docs/CASES.md)")
        ->type_name("METRIC")
        ->required()
        ->check(CLI::Validator([](std::string &t) { return check_tune_metric(t); }, "", "metric"));
    cmd->add_option("--subject-to", *bound_text, "a bound every feasible run meets; repeatable")
        ->type_name("METRIC<=X|METRIC>=X")
        ->allow_extra_args(false)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->check(CLI::Validator([](std::string &t) { TuneConstraint k; return parse_constraint(t, k); }, "", "bound"));
    cmd->add_option("--evaluations", o->evaluations, "runs in all, shared by the starts, 1.." + std::to_string(kMaxEvaluations) + " (default 40)")
        ->type_name("N")
        ->check(integer_in(1, kMaxEvaluations));
    cmd->add_option("--starts", o->starts, "optimisers side by side, 1.." + std::to_string(kMaxStarts) + " (default 4)")
        ->type_name("S")
        ->check(integer_in(1, kMaxStarts));
    cmd->add_option("--seed", o->seed, "the other starts' points are drawn from it (default 1)")->type_name("N")->check(integer_in(0, 1L << 31));
    cmd->add_option("--unmeasured", o->unmeasured, "the value the optimiser sees for a metric a run does not measure\n(default 1000)")
        ->type_name("V")
        ->check(finite_number());
    cmd->add_flag("--keep-bundles", o->keep_bundles, "keep every run's whole bundle (default: its metrics, verdict and log)");
    add_jobs(*cmd, o->jobs);
    add_out(*cmd, o->out, "DIR", "the results and a bundle per run, OUT/runs/s<start>_e<k> (default out/tune)");
    cmd->callback([&chosen, o, vary_text, bound_text] {
        o->vary.clear();
        o->constraints.clear();
        for (const auto &t : *vary_text) {
            TuneVary v;
            if (const std::string why = parse_vary(t, v); !why.empty()) throw CLI::ValidationError("--vary", why);
            for (const auto &w : o->vary)
                if (w.name == v.name) throw CLI::ValidationError("--vary", v.name + " is varied twice");
            o->vary.push_back(v);
        }
        if (o->vary.size() > kMaxVary) throw CLI::ValidationError("--vary", "at most " + std::to_string(kMaxVary) + " parameters");
        for (const auto &t : *bound_text) {
            TuneConstraint k;
            if (const std::string why = parse_constraint(t, k); !why.empty()) throw CLI::ValidationError("--subject-to", why);
            o->constraints.push_back(k);
        }
        if (o->evaluations < o->starts)
            throw CLI::ValidationError("--evaluations", std::to_string(o->evaluations) + " is fewer than the " + std::to_string(o->starts) +
                                                            " starts (--starts)");
        chosen = [o] { return cmd_tune(*o); };
    });
}

}  // namespace hil
