// SPDX-License-Identifier: MIT
// Case matrices: one case expanded over its keys' values, at the YAML level (case_matrix.hpp).
#include "case_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "case_file.hpp"
#include "link_protocol.hpp"

namespace hil {
namespace fs = std::filesystem;

namespace {

// A path's parts: faults[0].start_s is {faults, [0]}, {start_s, []}.
struct PathPart {
    std::string key;
    std::vector<size_t> index;
};

constexpr const char *kDistributions[] = {"values", "uniform", "normal", "integers", "choice"};

std::vector<PathPart> split_path(const Reader &r, const YAML::Node &at, const std::string &path) {
    std::vector<PathPart> parts;
    size_t i = 0;
    const auto bad = [&](const std::string &why) { r.fail(at, "matrix path '" + path + "': " + why); };
    while (i < path.size()) {
        PathPart p;
        while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) p.key += path[i++];
        if (p.key.empty()) bad("a key (letters, digits, '_') expected at character " + std::to_string(i + 1));
        while (i < path.size() && path[i] == '[') {
            size_t j = ++i;
            while (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
            if (j == i || j >= path.size() || path[j] != ']' || j - i > 4) bad("an index [N] (0..9999) expected at character " + std::to_string(i));
            p.index.push_back(std::stoul(path.substr(i, j - i)));
            i = j + 1;
        }
        parts.push_back(p);
        if (i < path.size()) {
            if (path[i] != '.') bad("'.' or '[' expected at character " + std::to_string(i + 1));
            if (++i == path.size()) bad("ends in '.'");
        }
    }
    if (parts.empty()) bad("empty");
    if (parts.front().key == "rig") parts.front().key = "rig_overrides";  // rig.mass_kg: the preset's value changed
    return parts;
}

// The first parts of a path checked against the schema's tables, so a misspelt key is
// refused at the matrix's line before any instance is made; deeper keys the case
// parser checks on every instance.
void check_path(const Reader &r, const YAML::Node &at, const std::string &path, const std::vector<PathPart> &parts) {
    const auto bad = [&](const std::string &why) { r.fail(at, "matrix path '" + path + "': " + why); };
    const std::string &head = parts.front().key;
    if (head == "name" || head == "matrix" || head == "labels" || head == "description")
        bad("'" + head + "' is not varied (an instance's name is NAME@K)");
    bool known = false;
    for (const auto &k : case_key_specs()) known = known || head == k.key;
    if (!known) bad("unknown case key '" + head + "' (docs/CASES.md; rig.NAME for a rig parameter)");
    const auto second = [&](const char *what) -> const PathPart & {
        if (parts.size() != 2) bad(std::string("name one ") + what + ": " + head + ".NAME");
        return parts[1];
    };
    if (head == "rig_overrides") {
        const PathPart &p = second("rig parameter");
        known = false;
        for (const auto &s : rig_param_specs()) known = known || p.key == s.name;
        if (!known || !p.index.empty()) bad("unknown rig parameter '" + p.key + "' (docs/CASES.md, Rig parameters)");
    } else if (head == "sensors") {
        const PathPart &p = second("sensor error");
        const SensorErrorSpec *spec = nullptr;
        for (const auto &s : sensor_error_specs())
            if (p.key == s.key) spec = &s;
        if (!spec) bad("unknown sensor error '" + p.key + "' (docs/CASES.md, Sensor errors)");
        if (p.index.size() > (spec->per_axis ? 1u : 0u) || (!p.index.empty() && p.index[0] > 2))
            bad(spec->per_axis ? "an axis is [0], [1] or [2]" : "one value for every axis: no index");
    } else if (head == "params") {
        const PathPart &p = second("firmware parameter");
        if (!p.index.empty() || !hlink::param_spec(p.key.c_str())) bad("unknown firmware parameter '" + p.key + "' (firmware/LINK.md)");
    } else if (head == "faults") {
        if (parts.size() != 2 || parts[0].index.size() != 1 || !parts[1].index.empty())
            bad("a fault's key is faults[N].KEY");
        static const std::set<std::string> keys = {"type", "target", "start_s", "end_s", "value", "width_s"};
        if (!keys.count(parts[1].key)) bad("a fault has type, target, start_s, end_s, value, or width_s (end_s = start_s + width_s)");
    }
}

double number_of(const Reader &r, const YAML::Node &n, const std::string &key) { return r.number(n, key, -1e300, 1e300); }

MatrixAxis read_axis(const Reader &r, const std::string &path, const YAML::Node &spec, bool random) {
    MatrixAxis a;
    a.path = path;
    a.line = spec.Mark().line + 1;
    r.only(spec, "matrix axis " + path, {"values", "uniform", "normal", "integers", "choice", "clip", "relative"});
    int given = 0;
    for (const char *d : kDistributions) given += spec[d] ? 1 : 0;
    if (given != 1) r.fail(spec, "matrix axis " + path + " needs one of values, uniform, normal, integers, choice");
    const auto pair = [&](const char *key) {
        const YAML::Node n = spec[key];
        if (!n.IsSequence() || n.size() != 2) r.fail(n, std::string("'") + key + "' is [low, high]");
        return std::pair{number_of(r, n[0], key), number_of(r, n[1], key)};
    };
    const auto list = [&](const char *key) {
        const YAML::Node n = spec[key];
        if (!n.IsSequence() || n.size() == 0 || n.size() > kMaxMatrixInstances)
            r.fail(n, std::string("'") + key + "' is a list of 1 to " + std::to_string(kMaxMatrixInstances) + " values");
        for (const auto &v : n) {
            if (!v.IsScalar()) r.fail(v, std::string("a value of '") + key + "' is a number or a word, not a list or mapping");
            a.values.push_back(v);
        }
    };
    if (spec["values"]) {
        if (random) r.fail(spec["values"], "matrix axis " + path + ": with draws, a list of values is 'choice' (one drawn each time)");
        a.kind = MatrixAxis::Values;
        list("values");
    } else if (!random) {
        r.fail(spec, "matrix axis " + path + ": without draws the matrix is a product of 'values' lists; give 'draws: N' to draw");
    } else if (spec["choice"]) {
        a.kind = MatrixAxis::Choice;
        list("choice");
    } else if (spec["uniform"]) {
        a.kind = MatrixAxis::Uniform;
        std::tie(a.a, a.b) = pair("uniform");
        if (!(a.b > a.a)) r.fail(spec["uniform"], "uniform [low, high] needs low < high");
    } else if (spec["normal"]) {
        a.kind = MatrixAxis::Normal;
        std::tie(a.a, a.b) = pair("normal");
        if (!(a.b > 0)) r.fail(spec["normal"], "normal [mean, standard deviation] needs a standard deviation above 0");
    } else {
        a.kind = MatrixAxis::Integers;
        std::tie(a.a, a.b) = pair("integers");
        if (a.a != std::floor(a.a) || a.b != std::floor(a.b) || !(a.b >= a.a) || a.a < 0 || a.b > 4294967295.0)
            r.fail(spec["integers"], "integers [low, high] are whole numbers, 0 <= low <= high <= 4294967295");
    }
    if (spec["clip"]) {
        if (a.kind != MatrixAxis::Normal) r.fail(spec["clip"], "'clip' bounds a normal distribution only");
        a.clip = pair("clip");
        if (!(a.clip->second > a.clip->first)) r.fail(spec["clip"], "clip [low, high] needs low < high");
    }
    if (spec["relative"]) {
        a.relative = r.boolean(spec["relative"], "relative");
        if (a.relative)
            for (const auto &v : a.values) number_of(r, v, "a relative axis's value");
    }
    return a;
}

void read_campaign_criteria(const Reader &r, const YAML::Node &n, CaseMatrix &m) {
    if (!n.IsMap()) r.fail(n, "matrix 'criteria' is a mapping METRIC: {STAT: {min, max}} (or pass_fraction: {min, max})");
    const std::set<std::string> metrics(criterion_metrics().begin(), criterion_metrics().end());
    const auto limits = [&](const YAML::Node &lim, const std::string &metric, const std::string &stat) {
        r.only(lim, "campaign criterion " + (metric.empty() ? "" : metric + ".") + stat, {"min", "max"});
        CampaignCriterion c{metric, stat, std::nullopt, std::nullopt, lim.Mark().line + 1};
        if (lim["min"]) c.min = r.number(lim["min"], "min", -1e12, 1e12);
        if (lim["max"]) c.max = r.number(lim["max"], "max", -1e12, 1e12);
        if (!c.min && !c.max) r.fail(lim, "campaign criterion " + stat + " needs 'min' or 'max'");
        m.criteria.push_back(c);
    };
    for (const auto &kv : n) {
        const std::string k = kv.first.Scalar();
        if (k == "pass_fraction") {
            limits(kv.second, "", k);
            continue;
        }
        if (!metrics.count(k) && !(k.rfind("firmware.param.", 0) == 0 && hlink::param_spec(k.substr(15).c_str())))
            r.fail(kv.first, "unknown metric '" + k + "' in the matrix criteria (the criteria metrics of docs/CASES.md)");
        r.only(kv.second, "campaign criterion " + k, campaign_stat_names());
        for (const auto &st : kv.second) limits(st.second, k, st.first.Scalar());
    }
}

uint64_t mix64(uint64_t x) { return splitmix64(x); }

// A uniform number in [0, 1) for draw (instance k, axis j, stream s): a function of these
// alone, so an instance is made without drawing the ones before it.
double unit(uint64_t seed, size_t k, size_t j, unsigned s) {
    const uint64_t h = mix64(mix64(mix64(mix64(seed) ^ k) ^ j) ^ s);
    return static_cast<double>(h >> 11) * 0x1.0p-53;
}

std::string number_text(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v);
    return b;
}

// The key's value in the case as written, or nullptr; list indices must exist.
YAML::Node find(const YAML::Node &root, const std::vector<PathPart> &parts) {
    // Node's operator= writes through to the node it refers to: walk with reset().
    YAML::Node cur;
    cur.reset(root);
    for (const auto &p : parts) {
        if (!cur.IsMap() || !cur[p.key]) return YAML::Node();
        YAML::Node next;
        next.reset(cur[p.key]);
        for (size_t i : p.index) {
            if (!next.IsSequence() || next.size() <= i) return YAML::Node();
            YAML::Node e;
            e.reset(next[i]);
            next.reset(e);
        }
        cur.reset(next);
    }
    return cur;
}

// The value a relative axis multiplies: the case's own (the preset's, the datasheet's
// default) where the case does not write it.
double nominal(const Reader &r, const YAML::Node &root, const MatrixAxis &a, const std::vector<PathPart> &parts, const Case &base) {
    const std::string &head = parts.front().key;
    if (head == "rig_overrides")
        for (const auto &s : rig_param_specs())
            if (parts[1].key == s.name) return base.rig.*(s.field);
    if (head == "sensors") {
        Case copy = base;
        for (const auto &s : sensor_error_specs())
            if (parts[1].key == s.key) return s.axis(copy, parts[1].index.empty() ? 0 : static_cast<int>(parts[1].index[0])).*(s.field);
    }
    const YAML::Node n = find(root, parts);
    if (!n || !n.IsScalar()) {
        throw InputError(r.file() + ":" + std::to_string(a.line) + ": matrix path '" + a.path +
                         "' is relative, and the case writes no number there to scale");
    }
    try {
        return n.as<double>();
    } catch (const YAML::Exception &) {
        throw InputError(r.file() + ":" + std::to_string(a.line) + ": matrix path '" + a.path + "' is relative, and the case's value there is no number");
    }
}

// Sets the value at the path: mapping keys are added where missing (the parser checks them),
// list entries must exist.
void set_at(const Reader &r, YAML::Node doc, const MatrixAxis &a, const std::vector<PathPart> &parts, const YAML::Node &value) {
    const auto bad = [&](const std::string &why) {
        throw InputError(r.file() + ":" + std::to_string(a.line) + ": matrix path '" + a.path + "': " + why);
    };
    YAML::Node cur;
    cur.reset(doc);
    std::string where;
    for (size_t i = 0; i < parts.size(); ++i) {
        const PathPart &p = parts[i];
        const bool last = i + 1 == parts.size();
        where += (where.empty() ? "" : ".") + p.key;
        if (!cur.IsMap()) bad("the case's '" + where + "' is inside something that is not a mapping");
        if (!cur[p.key]) {
            if (!p.index.empty()) bad("the case has no list '" + where + "'");
            if (last) {
                cur[p.key] = value;
                return;
            }
            cur[p.key] = YAML::Node(YAML::NodeType::Map);
        }
        YAML::Node next;
        next.reset(cur[p.key]);
        for (size_t idx : p.index) {
            if (!next.IsSequence()) bad("the case's '" + where + "' is not a list");
            if (next.size() <= idx) bad("the case's '" + where + "' has " + std::to_string(next.size()) + " entries, no [" + std::to_string(idx) + "]");
            YAML::Node e;
            e.reset(next[idx]);
            next.reset(e);
            where += "[" + std::to_string(idx) + "]";
        }
        if (last) {
            if (!next.IsScalar() && !next.IsNull()) bad("the case's '" + where + "' is a list or mapping, not one value");
            next = value;
            return;
        }
        cur.reset(next);
    }
}

}  // namespace

const std::vector<std::string> &campaign_stat_names() {
    static const std::vector<std::string> names = {"pass_fraction", "min", "max", "mean", "p50", "p95", "p99", "worst"};
    return names;
}

CaseMatrix read_matrix(const Reader &r, const YAML::Node &root) {
    CaseMatrix m;
    const YAML::Node n = root.IsMap() ? root["matrix"] : YAML::Node();
    if (!n) return m;
    m.present = true;
    m.line = n.Mark().line + 1;
    r.only(n, "matrix", {"draws", "seed", "vary", "metrics", "criteria"});
    m.base_name = root["name"] ? r.text(root["name"], "name", 200) : fs::path(r.file()).stem().string();
    if (const YAML::Node d = n["draws"]) {
        const double v = r.number(d, "draws", 1, static_cast<double>(kMaxMatrixInstances));
        if (v != std::floor(v)) r.fail(d, "'draws' is a whole number");
        m.draws = static_cast<unsigned>(v);
    }
    if (const YAML::Node s = n["seed"]) {
        const double v = r.number(s, "seed", 0, 4294967295.0);
        if (v != std::floor(v)) r.fail(s, "the matrix 'seed' is a whole number");
        m.seed = static_cast<uint64_t>(v);
    }
    const YAML::Node vary = n["vary"];
    if (!vary || !vary.IsMap() || vary.size() == 0) r.fail(vary ? vary : n, "a matrix needs 'vary': a mapping of PATH: {values | uniform | normal | integers | choice}");
    for (const auto &kv : vary) {
        const std::string path = kv.first.Scalar();
        const std::vector<PathPart> parts = split_path(r, kv.first, path);
        check_path(r, kv.first, path, parts);
        m.axes.push_back(read_axis(r, path, kv.second, m.draws > 0));
    }
    if (m.draws) {
        m.instances = m.draws;
    } else {
        m.instances = 1;
        for (const auto &a : m.axes) {
            m.instances *= a.values.size();
            if (m.instances > kMaxMatrixInstances)
                r.fail(n, "the matrix's product holds more than " + std::to_string(kMaxMatrixInstances) + " instances (split the case)");
        }
    }
    if (const YAML::Node mt = n["metrics"]) {
        if (!mt.IsSequence()) r.fail(mt, "matrix 'metrics' is a list of metric names");
        const std::set<std::string> known(criterion_metrics().begin(), criterion_metrics().end());
        for (const auto &x : mt) {
            const std::string k = r.text(x, "metrics", 100);
            if (!known.count(k)) r.fail(x, "unknown metric '" + k + "' (the criteria metrics of docs/CASES.md)");
            m.metrics.push_back(k);
        }
    }
    if (const YAML::Node cr = n["criteria"]) read_campaign_criteria(r, cr, m);
    // Fail-closed: every instance must pass unless the criteria say what share may fail.
    if (std::none_of(m.criteria.begin(), m.criteria.end(), [](const CampaignCriterion &c) { return c.metric.empty(); }))
        m.criteria.insert(m.criteria.begin(), {"", "pass_fraction", 1.0, std::nullopt, m.line});
    return m;
}

std::string matrix_base_yaml(const YAML::Node &root) {
    YAML::Node doc = YAML::Clone(root);
    doc.remove("matrix");
    YAML::Emitter out;
    out << doc;
    return std::string(out.c_str()) + "\n";
}

MatrixInstance matrix_instance(const Reader &r, const YAML::Node &root, const CaseMatrix &m, size_t k, const Case &base) {
    MatrixInstance inst;
    inst.index = k;
    inst.name = m.base_name + "@" + std::to_string(k);
    YAML::Node doc = YAML::Clone(root);
    doc.remove("matrix");
    doc["name"] = inst.name;
    // Product: the last axis varies fastest, as nested loops in the order written.
    std::vector<size_t> digit(m.axes.size(), 0);
    for (size_t j = m.axes.size(), rest = k; j-- > 0;) {
        if (m.draws) break;
        digit[j] = rest % m.axes[j].values.size();
        rest /= m.axes[j].values.size();
    }
    std::vector<std::pair<const MatrixAxis *, YAML::Node>> widths;
    for (size_t j = 0; j < m.axes.size(); ++j) {
        const MatrixAxis &a = m.axes[j];
        const std::vector<PathPart> parts = split_path(r, YAML::Node(), a.path);
        YAML::Node value;
        double x = NAN;
        const double u = unit(m.seed, k, j, 0);
        switch (a.kind) {
        case MatrixAxis::Values: value = YAML::Clone(a.values[digit[j]]); break;
        case MatrixAxis::Choice:
            value = YAML::Clone(a.values[std::min(a.values.size() - 1, static_cast<size_t>(u * static_cast<double>(a.values.size())))]);
            break;
        case MatrixAxis::Uniform: x = a.a + (a.b - a.a) * u; break;
        case MatrixAxis::Normal: {
            // Box-Muller from two of the draw's streams; 1 - u is in (0, 1], so the log is finite.
            const double z = std::sqrt(-2.0 * std::log(1.0 - u)) * std::cos(2.0 * M_PI * unit(m.seed, k, j, 1));
            x = a.a + a.b * z;
            if (a.clip) x = std::min(std::max(x, a.clip->first), a.clip->second);
            break;
        }
        case MatrixAxis::Integers: {
            const double span = a.b - a.a + 1;
            x = a.a + std::min(span - 1, std::floor(u * span));
            break;
        }
        }
        if (a.relative) {
            const double factor = std::isnan(x) ? value.as<double>() : x;
            x = factor * nominal(r, root, a, parts, base);
        }
        if (!std::isnan(x)) value = YAML::Node(a.kind == MatrixAxis::Integers && !a.relative ? std::to_string(static_cast<uint64_t>(x)) : number_text(x));
        if (parts.front().key == "faults" && parts[1].key == "width_s") {
            widths.push_back({&a, value});  // end_s = start_s + width_s, once start_s has its value
            continue;
        }
        set_at(r, doc, a, parts, value);
        inst.values.push_back({a.path, value.Scalar()});
    }
    for (const auto &[a, value] : widths) {
        const std::vector<PathPart> parts = split_path(r, YAML::Node(), a->path);
        std::vector<PathPart> start = parts;
        start[1].key = "start_s";
        const YAML::Node s = find(doc, start);
        double t0 = 0, w = 0;
        try {
            t0 = s.as<double>();
            w = value.as<double>();
        } catch (const YAML::Exception &) {
            throw InputError(r.file() + ":" + std::to_string(a->line) + ": matrix path '" + a->path + "': width_s and the fault's start_s must be numbers");
        }
        std::vector<PathPart> end = parts;
        end[1].key = "end_s";
        set_at(r, doc, *a, end, YAML::Node(number_text(t0 + w)));
        inst.values.push_back({a->path, value.Scalar()});
    }
    YAML::Emitter out;
    out << doc;
    std::string head = "# " + inst.name + ": instance " + std::to_string(k) + " of " + std::to_string(m.instances) + " of the matrix in " +
                       fs::path(r.file()).filename().string() + ";";
    for (const auto &[p, v] : inst.values) head += " " + p + " = " + v + ";";
    head.back() = '\n';
    inst.yaml = head + out.c_str() + "\n";
    return inst;
}

std::string matrix_schema_markdown() {
    return "\n## Case matrices (matrix)\n\n"
           "`matrix:` expands the case into instances, each the case's YAML with the matrix key removed, the name "
           "`NAME@K` (K from 0) and every varied path set; the case parser then checks each as any case. "
           "`hil suite` and `hil gate` run every instance (`hil run CASE --instance K` one of them), spread over "
           "`--shard i/n` like cases; a matrix case's instances are judged together by the campaign criteria, and "
           "each failed instance is written out as a case file (`OUT/failed_instances/REL@K.yaml`).\n\n"
           "| key | type | meaning |\n|---|---|---|\n"
           "| draws | integer [1, " + std::to_string(kMaxMatrixInstances) + "] | N random draws; absent: the product of every axis's `values` (at most " +
           std::to_string(kMaxMatrixInstances) + " instances) |\n"
           "| seed | integer [0, 4294967295], default 1 | the draws' seed: instance K's draw of axis J is SplitMix64 of (seed, K, J) |\n"
           "| vary | mapping PATH: AXIS | the keys varied: `seed`, `duration_s`, `faults[N].start_s`, `faults[N].width_s` (sets end_s = "
           "start_s + width_s), `faults[N].value`, `rig.NAME` (rig_overrides), `sensors.NAME` or `sensors.NAME[AXIS]`, `params.NAME`, "
           "any top-level number key; a mapping key is added if missing, a list entry must exist |\n"
           "| metrics | list of metric names | shown in the statistics beyond those the case's criteria judge |\n"
           "| criteria | mapping METRIC: {STAT: {min, max}}, pass_fraction: {min, max} | on the campaign's statistics; "
           "`pass_fraction: {min: 1}` (every instance passes) unless they give pass_fraction |\n\n"
           "An AXIS is one of `values: [...]` (product only), `choice: [...]`, `uniform: [low, high]`, `normal: [mean, sd]` "
           "(Box-Muller; `clip: [low, high]` clamps), `integers: [low, high]`, and `relative: true` makes the value a factor "
           "on the case's own value there (the rig preset's, the datasheet default). STAT is one of pass_fraction (the share of "
           "instances whose criterion on the metric passed), min, max, mean, p50, p95, p99 (nearest rank: the value at rank "
           "ceil(P n / 100) of the n measured, sorted ascending) and worst (the max, or the min for a metric the case bounds "
           "from below only).\n";
}

}  // namespace hil
