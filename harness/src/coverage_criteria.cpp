// SPDX-License-Identifier: MIT
// Coverage criteria from YAML (coverage_criteria.hpp).
#include "coverage_criteria.hpp"

#include <fstream>
#include <sstream>

namespace hil {
namespace {

const std::vector<std::string> kShares = {"lines_pct", "branches_pct", "functions_pct"};

void load_shares(const Reader &r, const YAML::Node &m, const std::string &where, const std::string &kind,
                 const std::string &scope, std::vector<CoverageLimit> &out, bool with_scopes) {
    std::vector<std::string> keys = kShares;
    if (with_scopes) keys.insert(keys.end(), {"files", "functions"});
    r.only(m, where, keys);
    bool any = false;
    for (const std::string &share : kShares) {
        const YAML::Node n = m[share];
        if (!n) continue;
        r.only(n, where + "." + share, {"min"});
        if (!n["min"]) r.fail(n, where + "." + share + " needs 'min' (a share in %)");
        out.push_back({share, kind, scope, r.number(n["min"], share + ".min", 0.0, 100.0), n.Mark().line + 1});
        any = true;
    }
    if (!with_scopes && !any) r.fail(m, where + " needs lines_pct, branches_pct or functions_pct");
}

}  // namespace

std::vector<CoverageLimit> load_coverage_limits(const Reader &r, const YAML::Node &coverage) {
    std::vector<CoverageLimit> out;
    if (!coverage.IsMap()) r.fail(coverage, "criterion coverage must be a mapping (lines_pct, branches_pct, functions_pct, files, functions)");
    load_shares(r, coverage, "criterion coverage", "", "", out, true);
    for (const char *kind : {"files", "functions"}) {
        const YAML::Node scopes = coverage[kind];
        if (!scopes) continue;
        if (!scopes.IsMap() || scopes.size() == 0)
            r.fail(scopes, std::string("coverage.") + kind + " must be a mapping of " + (kind[1] == 'i' ? "path" : "function name") +
                               ": {lines_pct: {min: P}, ...}");
        for (const auto &kv : scopes) {
            const std::string scope = r.text(kv.first, std::string("coverage.") + kind, 300);
            if (scope.empty()) r.fail(kv.first, std::string("coverage.") + kind + ": an empty name");
            load_shares(r, kv.second, "coverage." + std::string(kind) + "." + scope, kind[1] == 'i' ? "file" : "function", scope,
                        out, false);
        }
    }
    if (out.empty()) r.fail(coverage, "criterion coverage names no share (lines_pct, branches_pct, functions_pct)");
    return out;
}

std::vector<CoverageLimit> load_coverage_limits_file(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot read the coverage criteria");
    std::stringstream text;
    text << in.rdbuf();
    const Reader r(path);
    const YAML::Node root = load_yaml(r, text.str());
    if (!root.IsMap()) r.fail(root, "a coverage criteria file is a mapping: coverage: {lines_pct: {min: P}, ...}");
    r.only(root, "the coverage criteria file", {"coverage"});
    if (!root["coverage"]) r.fail(root, "a coverage criteria file needs 'coverage:'");
    return load_coverage_limits(r, root["coverage"]);
}

const char *coverage_criteria_doc() {
    return "`coverage: {lines_pct: {min: P}, branches_pct: {min: P}, functions_pct: {min: P}, files: {PATH: {...}}, "
           "functions: {NAME: {...}}}` on the image's coverage, recorded by the coverage plugin (a case with this criterion "
           "runs as with `hil run --coverage`): lines executed, conditional branches both taken and not taken (each way "
           "counts one), functions entered, in % of those with source lines in the ELF's DWARF; for the image, for the "
           "source files whose path ends in PATH, or for the functions named NAME (demangled, with or without parameters, "
           "or the symbol); a failing limit lists the uncovered lines, branches or functions";
}

}  // namespace hil
