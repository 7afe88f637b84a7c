// SPDX-License-Identifier: MIT
// Campaign statistics and criteria over a case matrix's instances (campaign_stats.hpp).
#include "campaign_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "case_file.hpp"
#include "cli.hpp"
#include "evaluate.hpp"
#include "plot.hpp"

namespace fs = std::filesystem;

namespace hil {

using json = nlohmann::json;

double nearest_rank(const std::vector<double> &ascending, unsigned p) {
    if (ascending.empty()) return NAN;
    const size_t n = ascending.size();
    const size_t rank = std::max<size_t>(1, (static_cast<size_t>(p) * n + 99) / 100);  // ceil(p n / 100)
    return ascending[std::min(rank, n) - 1];
}

json instance_record(const CaseMatrix &m, const MatrixInstance &inst, const Case &c) {
    // The metrics the statistics show: those the case judges, those the campaign judges, those it asks for.
    std::vector<std::string> names;
    const auto add = [&](const std::string &k) {
        if (!k.empty() && k != "console" && k != "events" && std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
    };
    for (const auto &cr : c.criteria) add(cr.metric);
    for (const auto &cr : m.criteria) add(cr.metric);
    for (const auto &k : m.metrics) add(k);
    json metrics = json::array();
    for (const auto &k : names) {
        bool upper = false, lower = false;
        for (const auto &cr : c.criteria)
            if (cr.metric == k) upper = upper || cr.max.has_value(), lower = lower || cr.min.has_value();
        metrics.push_back({{"name", k}, {"worst", lower && !upper ? "min" : "max"}});
    }
    json criteria = json::array();
    for (const auto &cr : m.criteria)
        criteria.push_back({{"metric", cr.metric}, {"stat", cr.stat}, {"min", cr.min ? json(*cr.min) : json(nullptr)},
                            {"max", cr.max ? json(*cr.max) : json(nullptr)}, {"line", cr.line}});
    json axes = json::array();
    for (const auto &a : m.axes) axes.push_back(a.path);
    json values = json::array();
    for (const auto &[p, v] : inst.values) values.push_back({{"path", p}, {"value", v}});
    return {{"campaign", m.base_name}, {"name", inst.name}, {"index", inst.index}, {"values", values},
            {"spec", {{"instances", m.instances}, {"draws", m.draws}, {"seed", m.seed}, {"axes", axes}, {"metrics", metrics},
                      {"criteria", criteria}}}};
}

namespace {

struct Instance {
    size_t index = 0;
    std::string name, rel, bundle;
    int code = kHarnessError;
    json record, metrics, verdict;
};

json read_json(const std::string &path) {
    std::ifstream in(path);
    if (!in) return json();
    return json::parse(in, nullptr, false);
}

// The instance's index from a rel ending in @K, or false.
bool instance_suffix(const std::string &rel, std::string &campaign, size_t &index) {
    const size_t at = rel.rfind('@');
    if (at == std::string::npos || at + 1 >= rel.size() || rel.size() - at > 6) return false;
    if (rel.find_first_not_of("0123456789", at + 1) != std::string::npos) return false;
    campaign = rel.substr(0, at);
    index = std::stoul(rel.substr(at + 1));
    return true;
}

struct MetricStats {
    std::string name, worst_is;
    std::vector<std::pair<double, size_t>> values;  // value, instance position
    size_t judged = 0, passed = 0, missing = 0;
    std::vector<double> sorted;
    double stat(const std::string &s, const std::vector<Instance> &inst, std::string *who = nullptr) const {
        if (s == "pass_fraction") return judged ? static_cast<double>(passed) / static_cast<double>(judged) : NAN;
        if (sorted.empty()) return NAN;
        if (s == "min") return sorted.front();
        if (s == "max") return sorted.back();
        if (s == "p50") return nearest_rank(sorted, 50);
        if (s == "p95") return nearest_rank(sorted, 95);
        if (s == "p99") return nearest_rank(sorted, 99);
        if (s == "mean") {
            double sum = 0;
            for (const auto &v : values) sum += v.first;  // in instance order: one order, one sum
            return sum / static_cast<double>(values.size());
        }
        // worst: the first instance (lowest index) with the extreme value
        const auto &best = *std::min_element(values.begin(), values.end(), [&](const auto &a, const auto &b) {
            return worst_is == "min" ? a.first < b.first : a.first > b.first;
        });
        if (who) *who = inst[best.second].name;
        return best.first;
    }
};

json num_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string shown(double v) { return std::isfinite(v) ? number_text(v) : std::string("-"); }

std::string cell(std::string text) {
    for (char &ch : text)
        if (ch == '|' || ch == '\n' || ch == '\r') ch = ' ';
    return text;
}

// One step per instance: the share of instances at or below each value.
std::string ecdf_svg(const MetricStats &m, const json &criteria) {
    Series s{"instances at or below", "#4477aa", {}, {}};
    const double n = static_cast<double>(m.sorted.size());
    for (size_t i = 0; i < m.sorted.size(); ++i) {
        s.x.push_back(m.sorted[i]);
        s.y.push_back(static_cast<double>(i) / n);
        s.x.push_back(m.sorted[i]);
        s.y.push_back(static_cast<double>(i + 1) / n);
    }
    Panel p{"distribution over " + std::to_string(m.sorted.size()) + " instances", "fraction of instances", {s}};
    for (const auto &c : criteria) {
        if (c["metric"] != m.name) continue;
        for (const char *side : {"min", "max"})
            if (c[side].is_number() && c["stat"] != "pass_fraction") {
                const double x = c[side].get<double>();
                p.series.push_back({c["stat"].get<std::string>() + " " + side + " " + number_text(x), "#cc3311", {x, x}, {0, 1}, true});
            }
    }
    for (const unsigned q : {50u, 95u, 99u}) {
        const double x = nearest_rank(m.sorted, q);
        p.series.push_back({"p" + std::to_string(q), q == 99 ? "#222222" : "#999999", {x, x}, {0, static_cast<double>(q) / 100}, true});
    }
    return svg_line_panels(m.name, m.name, {p});
}

struct Judged {
    json campaign;
    std::string md, html;
    int code = kHarnessError;
    std::string line;
};

Judged judge_one(const std::string &name, std::vector<Instance> &inst, const std::string &out) {
    Judged j;
    const json spec = inst.front().record["spec"];
    std::sort(inst.begin(), inst.end(), [](const Instance &a, const Instance &b) { return a.index < b.index; });
    size_t passed = 0, failed = 0, errors = 0;
    for (const auto &i : inst) (i.code == kPass ? passed : i.code == kFail ? failed : errors)++;
    const size_t n = inst.size();
    std::vector<MetricStats> stats;
    for (const auto &m : spec["metrics"]) {
        MetricStats ms;
        ms.name = m["name"].get<std::string>();
        ms.worst_is = m["worst"].get<std::string>();
        for (size_t k = 0; k < n; ++k) {
            const json *x = inst[k].metrics.is_object() ? lookup_metric(inst[k].metrics, ms.name) : nullptr;
            if (x && x->is_number()) ms.values.push_back({x->get<double>(), k});
            else ms.missing++;
            if (inst[k].verdict.is_object() && inst[k].verdict.contains("criteria") && inst[k].verdict["criteria"].is_array()) {
                bool judged = false, ok = true;
                for (const auto &cr : inst[k].verdict["criteria"])
                    if (cr.is_object() && cr.value("name", std::string()) == ms.name) judged = true, ok = ok && cr.value("pass", false);
                ms.judged += judged;
                ms.passed += judged && ok;
            }
        }
        for (const auto &v : ms.values) ms.sorted.push_back(v.first);
        std::sort(ms.sorted.begin(), ms.sorted.end());
        stats.push_back(std::move(ms));
    }
    // The campaign criteria.
    json rows = json::array();
    bool pass = true;
    for (const auto &c : spec["criteria"]) {
        const std::string metric = c["metric"], stat = c["stat"];
        double v = NAN;
        std::string who;
        if (metric.empty()) {
            v = n ? static_cast<double>(passed) / static_cast<double>(n) : NAN;
        } else {
            for (const auto &ms : stats)
                if (ms.name == metric) v = ms.stat(stat, inst, &who);
        }
        const bool ok = std::isfinite(v) && (!c["min"].is_number() || v >= c["min"].get<double>()) &&
                        (!c["max"].is_number() || v <= c["max"].get<double>());
        std::string limit;
        if (c["min"].is_number()) limit += ">= " + number_text(c["min"].get<double>());
        if (c["max"].is_number()) limit += std::string(limit.empty() ? "" : ", ") + "<= " + number_text(c["max"].get<double>());
        const std::string label = metric.empty() ? stat : metric + "." + stat;
        rows.push_back({{"name", label}, {"measured", num_or_null(v)}, {"limit", limit}, {"pass", ok},
                        {"message", label + " = " + shown(v) + (who.empty() ? "" : " (" + who + ")") + ", limit " + limit}});
        pass = pass && ok;
    }
    j.code = errors ? kHarnessError : pass ? kPass : kFail;
    const char *word = verdict_word(j.code);
    json mj = json::array();
    for (const auto &ms : stats) {
        std::string who;
        const double worst = ms.stat("worst", inst, &who);
        mj.push_back({{"name", ms.name}, {"measured", ms.values.size()}, {"missing", ms.missing},
                      {"pass_fraction", num_or_null(ms.stat("pass_fraction", inst))}, {"min", num_or_null(ms.stat("min", inst))},
                      {"p50", num_or_null(ms.stat("p50", inst))}, {"p95", num_or_null(ms.stat("p95", inst))},
                      {"p99", num_or_null(ms.stat("p99", inst))}, {"max", num_or_null(ms.stat("max", inst))},
                      {"mean", num_or_null(ms.stat("mean", inst))}, {"worst_is", ms.worst_is}, {"worst", num_or_null(worst)},
                      {"worst_instance", who}});
    }
    json list = json::array();
    for (const auto &i : inst) {
        json m = json::object();
        for (const auto &ms : stats) {
            const json *x = i.metrics.is_object() ? lookup_metric(i.metrics, ms.name) : nullptr;
            m[ms.name] = x && x->is_number() ? *x : json(nullptr);
        }
        list.push_back({{"name", i.name}, {"verdict", verdict_word(i.code)}, {"values", i.record["values"]}, {"metrics", m}});
    }
    j.campaign = {{"campaign", name}, {"instances", n}, {"passed", passed}, {"failed", failed}, {"errors", errors},
                  {"verdict", word}, {"seed", spec["seed"]}, {"draws", spec["draws"]}, {"axes", spec["axes"]},
                  {"criteria", rows}, {"metrics", mj}, {"instance_list", list}};
    // Each failed instance as a case of its own: the YAML that ran, from its bundle.
    for (const auto &i : inst) {
        if (i.code == kPass) continue;
        std::ifstream in(i.bundle + "/case.yaml", std::ios::binary);
        if (!in) continue;
        const fs::path file = fs::path(out) / kFailedInstancesDir / (i.rel + ".yaml");
        std::error_code ec;
        fs::create_directories(file.parent_path(), ec);
        std::ofstream o(file, std::ios::binary);
        o << "# Reproduces " << i.name << " (" << verdict_word(i.code) << " in campaign " << name
          << "). File references (image, params_file, a rig or board by path) are relative to the matrix case's folder:\n"
          << "# copy this file beside it, then: hil run " << fs::path(i.rel).filename().string() << ".yaml\n"
          << in.rdbuf();
    }
    // campaign.md
    std::ostringstream md;
    md << "## Campaign " << name << ": " << word << "\n\n- " << n << " instances (" << (spec["draws"].get<unsigned>() ? "random draws, seed " + spec["seed"].dump() : std::string("product"))
       << "): " << passed << " passed, " << failed << " failed, " << errors << " harness errors\n- varied: ";
    for (const auto &a : spec["axes"]) md << "`" << a.get<std::string>() << "` ";
    md << "\n\n| campaign criterion | verdict | measured |\n|---|---|---|\n";
    for (const auto &r : rows) md << "| " << cell(r["name"]) << " | " << (r["pass"].get<bool>() ? "PASS" : "FAIL") << " | " << cell(r["message"]) << " |\n";
    md << "\n| metric | measured | pass fraction | min | p50 | p95 | p99 | max | mean | worst (instance) |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto &m : mj) {
        const auto v = [](const json &x) { return x.is_number() ? number_text(x.get<double>()) : std::string("-"); };
        md << "| " << cell(m["name"]) << " | " << m["measured"].get<size_t>() << " of " << n << " | " << v(m["pass_fraction"]) << " | " << v(m["min"])
           << " | " << v(m["p50"]) << " | " << v(m["p95"]) << " | " << v(m["p99"]) << " | " << v(m["max"]) << " | " << v(m["mean"]) << " | "
           << v(m["worst"]) << " (" << cell(m["worst_instance"]) << ") |\n";
    }
    if (failed + errors) {
        md << "\nNot passed, each written out as a case (`" << kFailedInstancesDir << "/REL@K.yaml`):";
        size_t shown_n = 0;
        for (const auto &i : inst)
            if (i.code != kPass && shown_n++ < 50) md << " `" << i.name << "`";
        md << (failed + errors > 50 ? " ..." : "") << "\n";
    }
    j.md = md.str();
    // campaign.html: the same tables, a distribution plot per metric, every instance.
    std::ostringstream h;
    h << "<h2>Campaign " << xml_escape(name) << ": " << word << "</h2>\n<p>" << n << " instances: " << passed << " passed, " << failed
      << " failed, " << errors << " harness errors. Percentiles are nearest rank.</p>\n<table><tr><th>campaign criterion</th><th>verdict</th><th>measured</th></tr>\n";
    for (const auto &r : rows)
        h << "<tr><td>" << xml_escape(r["name"]) << "</td><td>" << (r["pass"].get<bool>() ? "PASS" : "FAIL") << "</td><td>" << xml_escape(r["message"]) << "</td></tr>\n";
    h << "</table>\n<table><tr><th>metric</th><th>measured</th><th>pass fraction</th><th>min</th><th>p50</th><th>p95</th><th>p99</th><th>max</th><th>mean</th><th>worst (instance)</th></tr>\n";
    for (const auto &m : mj) {
        const auto v = [](const json &x) { return x.is_number() ? number_text(x.get<double>()) : std::string("-"); };
        h << "<tr><td>" << xml_escape(m["name"]) << "</td><td>" << m["measured"].get<size_t>() << "</td><td>" << v(m["pass_fraction"]) << "</td><td>" << v(m["min"])
          << "</td><td>" << v(m["p50"]) << "</td><td>" << v(m["p95"]) << "</td><td>" << v(m["p99"]) << "</td><td>" << v(m["max"]) << "</td><td>" << v(m["mean"])
          << "</td><td>" << v(m["worst"]) << " (" << xml_escape(m["worst_instance"]) << ")</td></tr>\n";
    }
    h << "</table>\n";
    for (const auto &ms : stats)
        if (!ms.sorted.empty()) h << "<div>" << ecdf_svg(ms, spec["criteria"]) << "</div>\n";
    h << "<details><summary>every instance</summary><table><tr><th>instance</th><th>verdict</th><th>values</th>";
    for (const auto &ms : stats) h << "<th>" << xml_escape(ms.name) << "</th>";
    h << "</tr>\n";
    for (const auto &i : list) {
        h << "<tr><td>" << xml_escape(i["name"]) << "</td><td>" << xml_escape(i["verdict"]) << "</td><td>";
        for (const auto &v : i["values"]) h << xml_escape(v["path"].get<std::string>() + " = " + v["value"].get<std::string>()) << "; ";
        h << "</td>";
        for (const auto &ms : stats) {
            const json &x = i["metrics"][ms.name];
            h << "<td>" << (x.is_number() ? number_text(x.get<double>()) : "-") << "</td>";
        }
        h << "</tr>\n";
    }
    h << "</table></details>\n";
    j.html = h.str();
    char line[400];
    std::snprintf(line, sizeof line, "campaign %s: %s: %zu instances, %zu passed, %zu failed, %zu errors", name.c_str(), word, n, passed,
                  failed, errors);
    j.line = line;
    for (const auto &r : rows) j.line += std::string("\n  ") + (r["pass"].get<bool>() ? "PASS " : "FAIL ") + r["message"].get<std::string>();
    return j;
}

}  // namespace

CampaignOutcome judge_campaigns(const std::string &out, const std::vector<CaseResult> &results, bool whole) {
    CampaignOutcome co;
    if (whole) {  // nothing left from an earlier run into the same folder
        std::error_code ec;
        for (const char *f : {"campaign.json", "campaign.md", "campaign.html"}) fs::remove(fs::path(out) / f, ec);
        fs::remove_all(fs::path(out) / kFailedInstancesDir, ec);
    }
    co.member.assign(results.size(), false);
    std::map<std::string, std::vector<Instance>> groups;
    for (size_t i = 0; i < results.size(); ++i) {
        const CaseResult &r = results[i];
        Instance in;
        std::string campaign;
        if (!instance_suffix(r.rel, campaign, in.index)) continue;
        in.record = read_json(r.bundle + "/instance.json");
        if (!in.record.is_object() || !in.record.contains("spec") || !in.record["spec"].is_object() || in.record.value("index", size_t(0)) != in.index)
            continue;  // no instance of a matrix: a case named so (an instance written out, say)
        co.member[i] = true;
        in.name = in.record.value("name", r.rel);
        in.rel = r.rel;
        in.bundle = r.bundle;
        in.code = r.code;
        in.metrics = read_json(r.bundle + "/metrics.json");
        in.verdict = read_json(r.bundle + "/verdict.json");
        groups[campaign].push_back(std::move(in));
    }
    if (groups.empty()) return co;
    json all = json::array();
    std::string md = "# Campaigns\n\n", html;
    for (auto &[name, inst] : groups) {
        const json spec = inst.front().record["spec"];
        std::string why;
        for (const auto &i : inst)
            if (i.record["spec"] != spec) why = i.rel + " was made from another matrix than " + inst.front().rel;
        const size_t expected = spec.value("instances", size_t(0));
        size_t errors = 0;
        for (const auto &i : inst) errors += i.code != kPass && i.code != kFail;
        if (!whole && why.empty()) {
            co.codes[name] = errors ? kHarnessError : kPass;
            co.lines.push_back("campaign " + name + ": " + std::to_string(inst.size()) + " of its " + std::to_string(expected) +
                               " instances in this shard (" + std::to_string(errors) + " harness errors); judged by hil merge");
            continue;
        }
        if (why.empty() && inst.size() != expected)
            why = "holds " + std::to_string(inst.size()) + " of its " + std::to_string(expected) + " instances";
        if (!why.empty()) {
            co.codes[name] = kHarnessError;
            co.lines.push_back("campaign " + name + ": error: " + why);
            all.push_back({{"campaign", name}, {"verdict", "error"}, {"error", why}});
            md += "## Campaign " + name + ": error\n\n" + why + "\n\n";
            continue;
        }
        Judged j = judge_one(name, inst, out);
        co.codes[name] = j.code;
        co.lines.push_back(j.line);
        all.push_back(j.campaign);
        md += j.md + "\n";
        html += j.html;
    }
    if (!whole) return co;
    std::ofstream(out + "/campaign.json") << json({{"campaigns", all}}).dump(2) << "\n";
    std::ofstream(out + "/campaign.md") << md;
    std::ofstream(out + "/campaign.html") << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>hilbench campaigns</title>"
                                             "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;margin:1em 0}"
                                             "td,th{border:1px solid #ccc;padding:2px 6px;font-size:13px}</style></head><body>\n<h1>Campaigns</h1>\n"
                                          << html << "</body></html>\n";
    return co;
}

}  // namespace hil
