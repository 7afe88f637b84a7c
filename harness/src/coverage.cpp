// SPDX-License-Identifier: MIT
// Coverage records (coverage.hpp): the plugin's file read back, the lcov tracefile, the
// bench's coverage.json and its merge, shares and the coverage criteria. The profile, the
// flame graph and genhtml are coverage_report.cpp's.
#include "coverage.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "yaml_reader.hpp"  // InputError

namespace hil {
using nlohmann::json;

RawCoverage read_raw_coverage(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": no coverage recorded (the plugin writes it when QEMU exits)");
    RawCoverage raw;
    std::string line;
    int n = 0;
    bool ended = false;
    while (std::getline(in, line)) {
        ++n;
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        const auto fail = [&] {
            throw InputError(path + ":" + std::to_string(n) + ": not a line the coverage plugin writes: " + line.substr(0, 80));
        };
        if (n == 1) {
            if (line != "hil-coverage 2") fail();
            continue;
        }
        if (ended) fail();
        if (tag == "tb") {
            RawCoverage::Tb t{};
            if (!(s >> std::hex >> t.start >> t.end >> std::dec >> t.execs) || t.end <= t.start) fail();
            raw.tbs.push_back(t);
        } else if (tag == "br") {
            RawCoverage::Branch b{};
            if (!(s >> std::hex >> b.addr >> b.target >> std::dec >> b.taken >> b.not_taken >> b.unresolved)) fail();
            raw.branches.push_back(b);
        } else if (tag == "sp") {
            RawCoverage::SpStore st{};
            if (!(s >> std::hex >> st.insn >> st.lowest >> std::dec >> st.count)) fail();
            raw.stores.push_back(st);
        } else if (tag == "cn") {
            RawCoverage::PathNode d{};
            std::string lowest;
            if (!(s >> std::dec >> d.id >> d.parent >> std::hex >> d.entry >> d.kind >> lowest) || d.id != raw.nodes.size() ||
                d.parent > d.id || (d.kind != 'r' && d.kind != 'c' && d.kind != 'x'))
                fail();
            d.lowest = lowest == "-" ? UINT64_MAX : std::stoull(lowest, nullptr, 16);
            raw.nodes.push_back(d);
        } else if (tag == "cp") {
            RawCoverage::PathCount p{};
            if (!(s >> std::dec >> p.node >> std::hex >> p.start >> p.end >> std::dec >> p.execs >> p.worst) || p.node >= raw.nodes.size() ||
                p.end <= p.start)
                fail();
            raw.path_counts.push_back(p);
        } else if (tag == "cw") {
            if (!(s >> std::hex >> raw.focus >> std::dec >> raw.focus_activations >> raw.focus_worst_instructions)) fail();
        } else if (tag == "cs") {
            if (!(s >> std::dec >> raw.unmatched_returns >> raw.stack_overflows >> raw.exceptions >> raw.resets >> raw.focus_abandoned)) fail();
        } else if (tag == "end") {
            ended = true;
        } else {
            fail();
        }
    }
    if (!ended) throw InputError(path + ": incomplete (no 'end' line): QEMU did not exit normally");
    return raw;
}

namespace {

// lcov's test names are letters, digits and '_'.
std::string test_name_of(const std::string &name) {
    std::string t = name;
    for (char &ch : t)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return t.empty() ? "run" : t;
}

std::string pct_text(double p) {
    char b[32];
    std::snprintf(b, sizeof b, "%.1f", p);
    return b;
}

// "a path ending in `file` at a '/'": firmware/src/x.cpp matches /work/firmware/src/x.cpp.
bool path_matches(const std::string &path, const std::string &file) {
    if (path == file) return true;
    return path.size() > file.size() && path.compare(path.size() - file.size(), file.size(), file) == 0 &&
           path[path.size() - file.size() - 1] == '/';
}

bool function_matches(const CovFunction &f, const std::string &name) {
    return f.name == name || f.pretty == name || f.symbol == name;
}

// Lines as a reader wants them: "12, 15-17".
std::string line_list(std::vector<unsigned> lines) {
    std::sort(lines.begin(), lines.end());
    lines.erase(std::unique(lines.begin(), lines.end()), lines.end());
    std::string out;
    for (size_t i = 0; i < lines.size();) {
        size_t j = i;
        while (j + 1 < lines.size() && lines[j + 1] == lines[j] + 1) ++j;
        out += (out.empty() ? "" : ", ") + std::to_string(lines[i]) + (j > i ? "-" + std::to_string(lines[j]) : "");
        i = j + 1;
    }
    return out;
}

json lines_json(const std::vector<CovLine> &lines) {
    json a = json::array();
    for (const auto &l : lines) a.push_back({l.file, l.line, l.count});
    return a;
}
json branches_json(const std::vector<CovBranch> &branches) {
    json a = json::array();
    for (const auto &b : branches) a.push_back({b.file, b.line, b.block, b.addr, b.taken, b.not_taken});
    return a;
}
std::vector<CovLine> lines_of(const json &a) {
    std::vector<CovLine> v;
    for (const auto &x : a) v.push_back({x.at(0).get<std::string>(), x.at(1).get<unsigned>(), x.at(2).get<uint64_t>()});
    return v;
}
std::vector<CovBranch> branches_of(const json &a) {
    std::vector<CovBranch> v;
    for (const auto &x : a) {
        CovBranch b;
        b.file = x.at(0).get<std::string>();
        b.line = x.at(1).get<unsigned>();
        b.block = x.at(2).get<unsigned>();
        b.addr = x.at(3).get<uint64_t>();
        b.taken = x.at(4).get<int64_t>();
        b.not_taken = x.at(5).get<int64_t>();
        v.push_back(b);
    }
    return v;
}

int64_t add_count(int64_t a, int64_t b) { return a < 0 ? b : b < 0 ? a : a + b; }  // -1: never executed

void merge_lines(std::vector<CovLine> &into, const std::vector<CovLine> &more) {
    std::map<std::pair<std::string, unsigned>, uint64_t> m;
    for (const auto &l : into) m[{l.file, l.line}] += l.count;
    for (const auto &l : more) m[{l.file, l.line}] += l.count;
    into.clear();
    for (const auto &[k, n] : m) into.push_back({k.first, k.second, n});
}

void merge_branches(std::vector<CovBranch> &into, const std::vector<CovBranch> &more) {
    std::map<std::tuple<std::string, unsigned, unsigned>, CovBranch> m;
    for (const auto &b : into) m[{b.file, b.line, b.block}] = b;
    for (const auto &b : more) {
        auto [it, added] = m.emplace(std::make_tuple(b.file, b.line, b.block), b);
        if (added) continue;
        it->second.taken = add_count(it->second.taken, b.taken);
        it->second.not_taken = add_count(it->second.not_taken, b.not_taken);
    }
    into.clear();
    for (const auto &[k, b] : m) into.push_back(b);
}

}  // namespace

std::string lcov_tracefile(const Coverage &c, const std::string &test_name) {
    std::ostringstream o;
    o << "TN:" << test_name_of(test_name) << "\n";
    for (const auto &[file, lines] : c.files) {
        o << "SF:" << file << "\n";
        unsigned fnf = 0, fnh = 0;
        for (const auto &f : c.functions)
            if (f.file == file) o << "FN:" << f.line << "," << f.symbol << "\n";
        for (const auto &f : c.functions)
            if (f.file == file) {
                o << "FNDA:" << f.entries << "," << f.symbol << "\n";
                ++fnf;
                fnh += f.entries > 0;
            }
        o << "FNF:" << fnf << "\nFNH:" << fnh << "\n";
        unsigned brf = 0, brh = 0;
        if (const auto b = c.file_branches.find(file); b != c.file_branches.end())
            for (const auto &br : b->second)
                for (int k = 0; k < 2; ++k) {  // branch 0: taken, 1: not taken
                    const int64_t n = k == 0 ? br.taken : br.not_taken;
                    o << "BRDA:" << br.line << "," << br.block << "," << k << "," << (n < 0 ? std::string("-") : std::to_string(n)) << "\n";
                    ++brf;
                    brh += n > 0;
                }
        o << "BRF:" << brf << "\nBRH:" << brh << "\n";
        unsigned lf = 0, lh = 0;
        for (const auto &l : lines) {
            o << "DA:" << l.line << "," << l.count << "\n";
            ++lf;
            lh += l.count > 0;
        }
        o << "LF:" << lf << "\nLH:" << lh << "\nend_of_record\n";
    }
    return o.str();
}

json coverage_json(const Coverage &c) {
    CoverageSummary s;
    coverage_summary(c, "", "", s);
    const auto share = [](const Share &x) { return json{{"found", x.found}, {"hit", x.hit}, {"pct", x.pct()}}; };
    json j = {{"format", "hil-coverage 2"}, {"image", c.image}, {"instructions", c.instructions},
              {"outside_image_instructions", c.outside_image}, {"unresolved_branches", c.unresolved_branches},
              {"lines", share(s.lines)}, {"branches", share(s.branches)}, {"functions", share(s.functions)},
              {"stack", {{"top", c.stack_top}, {"bottom", c.stack_bottom}, {"deepest_bytes", c.stack_deepest_bytes}, {"deepest_in", c.stack_deepest_in}}},
              {"files", json::object()}, {"function_list", json::array()},
              {"call_paths", json::array()}, {"unmatched_returns", c.unmatched_returns},
              {"focus", {{"function", c.focus}, {"activations", c.focus_activations}, {"abandoned", c.focus_abandoned},
                         {"worst_instructions", c.focus_worst_instructions}}}};
    for (const auto &p : c.call_paths)
        j["call_paths"].push_back({{"frames", p.frames}, {"instructions", p.instructions}, {"worst_instructions", p.worst_instructions},
                                   {"stack_bytes", p.stack_bytes}});
    for (const auto &[file, lines] : c.files) {
        const auto b = c.file_branches.find(file);
        j["files"][file] = {{"lines", lines_json(lines)},
                            {"branches", branches_json(b == c.file_branches.end() ? std::vector<CovBranch>{} : b->second)}};
    }
    for (const auto &f : c.functions)
        j["function_list"].push_back({{"symbol", f.symbol}, {"name", f.name}, {"pretty", f.pretty}, {"file", f.file},
                                      {"line", f.line}, {"addr", f.addr}, {"size", f.size}, {"entries", f.entries},
                                      {"instructions", f.instructions}, {"stack_bytes", f.stack_bytes},
                                      {"lines", lines_json(f.lines)}, {"branches", branches_json(f.branches)}});
    return j;
}

namespace {
// A coverage.json may come from another machine (a shard): its names go into the lcov
// tracefile, genhtml's report and the flame graphs, so each must be one printable line, and
// a branch count at least -1 (never reached).
void check_names(const Coverage &c) {
    const auto check = [](const std::string &what, const std::string &t) {
        const auto control = [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F; };
        if (t.size() <= 4096 && std::none_of(t.begin(), t.end(), control)) return;
        std::string shown = t.substr(0, 80);
        std::replace_if(shown.begin(), shown.end(), control, '?');
        throw InputError("coverage.json: " + what + " '" + shown + "' holds a control character or is over 4096 bytes");
    };
    const auto check_branches = [](const std::vector<CovBranch> &bs) {
        for (const auto &b : bs)
            if (b.taken < -1 || b.not_taken < -1) throw InputError("coverage.json: a branch count below -1 at " + b.file.substr(0, 80));
    };
    check("image", c.image);
    check("function", c.stack_deepest_in);
    check("focus", c.focus);
    for (const auto &[file, lines] : c.files) check("file", file);
    for (const auto &[file, bs] : c.file_branches) check_branches(bs);
    for (const auto &f : c.functions) {
        for (const auto *t : {&f.symbol, &f.name, &f.pretty, &f.file}) check("function", *t);
        check_branches(f.branches);
    }
    for (const auto &p : c.call_paths)
        for (const auto &frame : p.frames) check("call path frame", frame);
}
}  // namespace

Coverage coverage_from_json(const json &j) {
    try {
        if (!j.is_object() || j.value("format", "") != "hil-coverage 2") throw InputError("not a coverage.json the bench wrote");
        Coverage c;
        c.image = j.at("image").get<std::string>();
        c.instructions = j.at("instructions").get<uint64_t>();
        c.outside_image = j.at("outside_image_instructions").get<uint64_t>();
        c.unresolved_branches = j.at("unresolved_branches").get<uint64_t>();
        c.stack_top = j.at("stack").at("top").get<uint64_t>();
        c.stack_bottom = j.at("stack").at("bottom").get<uint64_t>();
        c.stack_deepest_bytes = j.at("stack").at("deepest_bytes").get<int64_t>();
        c.stack_deepest_in = j.at("stack").at("deepest_in").get<std::string>();
        for (const auto &[file, v] : j.at("files").items()) {
            c.files[file] = lines_of(v.at("lines"));
            if (!v.at("branches").empty()) c.file_branches[file] = branches_of(v.at("branches"));
        }
        for (const auto &x : j.at("function_list")) {
            CovFunction f;
            f.symbol = x.at("symbol").get<std::string>();
            f.name = x.at("name").get<std::string>();
            f.pretty = x.at("pretty").get<std::string>();
            f.file = x.at("file").get<std::string>();
            f.line = x.at("line").get<unsigned>();
            f.addr = x.at("addr").get<uint64_t>();
            f.size = x.at("size").get<uint64_t>();
            f.entries = x.at("entries").get<uint64_t>();
            f.instructions = x.at("instructions").get<uint64_t>();
            f.stack_bytes = x.at("stack_bytes").get<int64_t>();
            f.lines = lines_of(x.at("lines"));
            f.branches = branches_of(x.at("branches"));
            c.functions.push_back(std::move(f));
        }
        for (const auto &x : j.at("call_paths")) {
            CallPath p;
            p.frames = x.at("frames").get<std::vector<std::string>>();
            p.instructions = x.at("instructions").get<uint64_t>();
            p.worst_instructions = x.at("worst_instructions").get<uint64_t>();
            p.stack_bytes = x.at("stack_bytes").get<int64_t>();
            c.call_paths.push_back(std::move(p));
        }
        c.unmatched_returns = j.at("unmatched_returns").get<uint64_t>();
        c.focus = j.at("focus").at("function").get<std::string>();
        c.focus_activations = j.at("focus").at("activations").get<uint64_t>();
        c.focus_abandoned = j.at("focus").at("abandoned").get<uint64_t>();
        c.focus_worst_instructions = j.at("focus").at("worst_instructions").get<uint64_t>();
        check_names(c);
        return c;
    } catch (const json::exception &e) {
        throw InputError(std::string("coverage.json: ") + e.what());
    }
}

Coverage merge_coverage(const std::vector<Coverage> &runs) {
    Coverage m;
    std::set<std::string> images;
    std::map<std::pair<std::string, std::string>, size_t> fn_index;  // (symbol, file)
    for (const auto &c : runs) {
        images.insert(c.image);
        m.instructions += c.instructions;
        m.outside_image += c.outside_image;
        m.unresolved_branches += c.unresolved_branches;
        if (c.stack_deepest_bytes > m.stack_deepest_bytes) {
            m.stack_deepest_bytes = c.stack_deepest_bytes;
            m.stack_deepest_in = c.stack_deepest_in;
            m.stack_top = c.stack_top;
            m.stack_bottom = c.stack_bottom;
        }
        for (const auto &[file, lines] : c.files) merge_lines(m.files[file], lines);
        for (const auto &[file, br] : c.file_branches) merge_branches(m.file_branches[file], br);
        for (const auto &f : c.functions) {
            auto [it, added] = fn_index.emplace(std::make_pair(f.symbol, f.file), m.functions.size());
            if (added) {
                m.functions.push_back(f);
                continue;
            }
            CovFunction &g = m.functions[it->second];
            g.entries += f.entries;
            g.instructions += f.instructions;
            g.stack_bytes = std::max(g.stack_bytes, f.stack_bytes);
            merge_lines(g.lines, f.lines);
            merge_branches(g.branches, f.branches);
        }
    }
    // Call paths summed per path; the worst activation is the worst of the runs', kept whole.
    std::map<std::vector<std::string>, CallPath> paths;
    const Coverage *worst = nullptr;
    for (const auto &c : runs) {
        m.unmatched_returns += c.unmatched_returns;
        m.focus_activations += c.focus_activations;
        m.focus_abandoned += c.focus_abandoned;
        if (!c.focus.empty() && (!worst || c.focus_worst_instructions > worst->focus_worst_instructions)) worst = &c;
        for (const auto &p : c.call_paths) {
            CallPath &q = paths[p.frames];
            q.frames = p.frames;
            q.instructions += p.instructions;
            q.stack_bytes = std::max(q.stack_bytes, p.stack_bytes);
        }
    }
    if (worst) {
        m.focus = worst->focus;
        m.focus_worst_instructions = worst->focus_worst_instructions;
        for (const auto &p : worst->call_paths)
            if (p.worst_instructions) paths[p.frames].worst_instructions = p.worst_instructions;
    }
    for (auto &[frames, p] : paths) m.call_paths.push_back(std::move(p));
    for (const auto &i : images) m.image += (m.image.empty() ? "" : " ") + i;
    return m;
}

bool coverage_summary(const Coverage &c, const std::string &kind, const std::string &scope, CoverageSummary &out) {
    out = {};
    const auto count_lines = [&](const std::vector<CovLine> &lines) {
        std::map<std::string, std::vector<unsigned>> missed;
        for (const auto &l : lines) {
            ++out.lines.found;
            if (l.count) ++out.lines.hit;
            else missed[l.file].push_back(l.line);
        }
        for (const auto &[f, ls] : missed) out.uncovered.push_back(f + ": lines " + line_list(ls) + " never executed");
    };
    const auto count_branches = [&](const std::vector<CovBranch> &branches) {
        for (const auto &b : branches) {
            out.branches.found += 2;
            out.branches.hit += (b.taken > 0) + (b.not_taken > 0);
            if (b.taken > 0 && b.not_taken > 0) continue;
            const char *why = b.taken < 0                        ? "never reached"
                              : b.taken == 0 && b.not_taken == 0 ? "never resolved"
                              : b.taken == 0                     ? "never taken"
                                                                 : "always taken";
            out.uncovered.push_back(b.file + ":" + std::to_string(b.line) + ": branch " + why);
        }
    };
    const auto count_function = [&](const CovFunction &f) {
        ++out.functions.found;
        if (f.entries) ++out.functions.hit;
        else out.uncovered.push_back(f.file + ":" + std::to_string(f.line) + ": function " + f.name + " never called");
    };
    if (kind.empty()) {
        for (const auto &f : c.functions)
            if (!f.file.empty()) count_function(f);
        for (const auto &[file, lines] : c.files) count_lines(lines);
        for (const auto &[file, br] : c.file_branches) count_branches(br);
        return true;
    }
    bool any = false;
    if (kind == "file") {
        for (const auto &f : c.functions)
            if (path_matches(f.file, scope)) count_function(f);
        for (const auto &[file, lines] : c.files)
            if (path_matches(file, scope)) {
                any = true;
                count_lines(lines);
                if (const auto b = c.file_branches.find(file); b != c.file_branches.end()) count_branches(b->second);
            }
        return any;
    }
    for (const auto &f : c.functions)
        if (!f.file.empty() && function_matches(f, scope)) {
            any = true;
            count_function(f);
            count_lines(f.lines);
            count_branches(f.branches);
        }
    return any;
}

json judge_coverage(const Coverage &c, const std::vector<CoverageLimit> &limits) {
    json rows = json::array();
    for (const auto &l : limits) {
        const std::string where = l.scope_kind.empty() ? std::string("the image") : l.scope_kind + " " + l.scope;
        const std::string name = "coverage." + (l.scope_kind.empty() ? std::string() : l.scope_kind + "." + l.scope + ".") + l.share;
        const std::string limit = ">= " + pct_text(l.min) + " %";
        CoverageSummary s;
        if (!coverage_summary(c, l.scope_kind, l.scope, s)) {
            rows.push_back({{"name", name}, {"min", l.min}, {"max", nullptr}, {"measured", nullptr}, {"limit", limit}, {"pass", false},
                            {"message", "coverage of " + where + ": no such " + l.scope_kind + " in the image's DWARF"}});
            continue;
        }
        const Share &share = l.share == "lines_pct" ? s.lines : l.share == "branches_pct" ? s.branches : s.functions;
        const bool pass = share.pct() + 1e-9 >= l.min;
        const std::string what = l.share.substr(0, l.share.size() - 4);  // lines, branches, functions
        std::string message = "coverage of " + where + ": " + what + " " + pct_text(share.pct()) + " % (" +
                              std::to_string(share.hit) + " of " + std::to_string(share.found) + "), limit " + limit;
        if (!pass) {
            // What is missing, of the kind the limit counts, at most 40 items.
            const char *want = l.share == "lines_pct" ? ": lines " : l.share == "branches_pct" ? ": branch " : ": function ";
            std::string missing;
            size_t shown = 0, total = 0;
            for (const auto &u : s.uncovered)
                if (u.find(want) != std::string::npos) {
                    ++total;
                    if (shown < 40) missing += (shown++ ? "; " : "") + u;
                }
            message += "; uncovered: " + missing + (total > shown ? "; and " + std::to_string(total - shown) + " more" : "");
        }
        rows.push_back({{"name", name}, {"min", l.min}, {"max", nullptr}, {"measured", share.pct()}, {"limit", limit},
                        {"pass", pass}, {"message", message}});
    }
    return rows;
}

}  // namespace hil
