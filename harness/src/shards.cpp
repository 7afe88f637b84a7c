// SPDX-License-Identifier: MIT
#include "shards.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "case_file.hpp"
#include "cli.hpp"
#include "image.hpp"

namespace fs = std::filesystem;

namespace hil {

const char *verdict_word(int code) { return code == kPass ? "pass" : code == kFail ? "fail" : "error"; }

int with_trailer(int code, const ShardInfo &info) {
    return code == kPass && !info.trailer.empty() && !info.allow_unsealed ? kFail : code;
}

namespace {
Shard read_shard_json(const std::string &folder);

// Text from a shard that goes into a report or a tracefile: printable, bounded.
bool plain_text(const std::string &t) {
    return t.size() <= 4096 && std::none_of(t.begin(), t.end(), [](char ch) { return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7F; });
}

// suite.json's "coverage": what every case recorded and the limits merge judges.
void read_shard_coverage(const std::string &path, const nlohmann::json &c, ShardInfo &info) {
    const auto bad = [&](const std::string &why) { throw InputError(path + ": 'coverage' " + why); };
    if (!c.is_object() || !c.contains("profile_function") || !c["profile_function"].is_string() || !c.contains("criteria") ||
        !c["criteria"].is_array())
        bad("is not {profile_function, criteria} (a corrupt or older suite.json)");
    info.coverage = true;
    info.profile_function = c["profile_function"].get<std::string>();
    if (!plain_text(info.profile_function)) bad("names a profile function with control characters or over 4096 bytes");
    if (c["criteria"].size() > 10000) bad("holds over 10000 criteria");
    for (const auto &x : c["criteria"]) {
        if (!x.is_object() || !x.contains("share") || !x["share"].is_string() || !x.contains("scope_kind") || !x["scope_kind"].is_string() ||
            !x.contains("scope") || !x["scope"].is_string() || !x.contains("min") || !x["min"].is_number() || !x.contains("line") ||
            !x["line"].is_number_unsigned())
            bad("holds a criterion that is not {share, scope_kind, scope, min, line}");
        CoverageLimit l;
        l.share = x["share"].get<std::string>();
        l.scope_kind = x["scope_kind"].get<std::string>();
        l.scope = x["scope"].get<std::string>();
        l.min = x["min"].get<double>();
        l.line = static_cast<int>(std::min<uint64_t>(x["line"].get<uint64_t>(), 1u << 30));
        if (l.share != "lines_pct" && l.share != "branches_pct" && l.share != "functions_pct") bad("criterion share '" + l.share.substr(0, 40) + "' is unknown");
        if (l.scope_kind != "" && l.scope_kind != "file" && l.scope_kind != "function") bad("criterion scope '" + l.scope_kind.substr(0, 40) + "' is unknown");
        if (!(l.min >= 0 && l.min <= 100)) bad("criterion minimum is outside [0, 100] %");
        if (!plain_text(l.scope)) bad("criterion names a file or function with control characters or over 4096 bytes");
        info.coverage_limits.push_back(l);
    }
}

bool same_limits(const std::vector<CoverageLimit> &a, const std::vector<CoverageLimit> &b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const CoverageLimit &x, const CoverageLimit &y) {
        return x.share == y.share && x.scope_kind == y.scope_kind && x.scope == y.scope && x.min == y.min && x.line == y.line;
    });
}
}  // namespace

nlohmann::json shard_coverage_json(const ShardInfo &info) {
    nlohmann::json criteria = nlohmann::json::array();
    for (const auto &l : info.coverage_limits)
        criteria.push_back({{"share", l.share}, {"scope_kind", l.scope_kind}, {"scope", l.scope}, {"min", l.min}, {"line", l.line}});
    return {{"profile_function", info.profile_function}, {"criteria", criteria}};
}

Shard read_shard(const std::string &folder) {
    try {
        return read_shard_json(folder);
    } catch (const nlohmann::json::exception &e) {  // a field of another type than the bench writes
        throw InputError(folder + "/suite.json: " + e.what());
    }
}

namespace {
Shard read_shard_json(const std::string &folder) {
    const std::string path = folder + "/suite.json";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw InputError(path + ": missing (not a hil suite or gate output folder)");
    if (fs::file_size(path, ec) > (64u << 20)) throw InputError(path + ": larger than 64 MiB");
    std::ifstream in(path);
    const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
    const auto field = [&](const char *key, bool (nlohmann::json::*is)() const noexcept) -> const nlohmann::json & {
        if (!s.is_object() || !s.contains(key) || !(s[key].*is)())
            throw InputError(path + ": '" + key + "' missing or of the wrong type (a corrupt or older suite.json)");
        return s[key];
    };
    Shard sh{folder, {}, {}};
    sh.info.kind = field("kind", &nlohmann::json::is_string).get<std::string>();
    sh.info.dir = field("dir", &nlohmann::json::is_string).get<std::string>();
    const uint64_t index = field("shard_index", &nlohmann::json::is_number_unsigned).get<uint64_t>();
    const uint64_t count = field("shard_count", &nlohmann::json::is_number_unsigned).get<uint64_t>();
    if (count < 1 || count > 10000 || index < 1 || index > count)
        throw InputError(path + ": shard " + std::to_string(index) + "/" + std::to_string(count) + " is not i/n with 1 <= i <= n <= 10000");
    sh.info.index = static_cast<unsigned>(index);
    sh.info.count = static_cast<unsigned>(count);
    sh.info.suite_digest = field("suite_digest", &nlohmann::json::is_string).get<std::string>();
    sh.info.board = field("board", &nlohmann::json::is_string).get<std::string>();
    for (const auto &c : field("suite_cases", &nlohmann::json::is_array)) {
        if (!c.is_string()) throw InputError(path + ": 'suite_cases' holds a non-string");
        sh.info.suite_cases.push_back(c.get<std::string>());
    }
    if (s.contains("coverage")) read_shard_coverage(path, s["coverage"], sh.info);
    if (sh.info.kind == "gate") {
        sh.info.image = field("image", &nlohmann::json::is_string).get<std::string>();
        sh.info.image_sha256 = field("image_sha256", &nlohmann::json::is_string).get<std::string>();
        sh.info.flash_sha256 = field("flash_sha256", &nlohmann::json::is_string).get<std::string>();
        sh.info.trailer = field("trailer", &nlohmann::json::is_string).get<std::string>();
        sh.info.allow_unsealed = field("allow_unsealed", &nlohmann::json::is_boolean).get<bool>();
    } else if (sh.info.kind != "suite") {
        throw InputError(path + ": 'kind' is neither suite nor gate");
    }
    for (const auto &c : field("cases", &nlohmann::json::is_array)) {
        if (!c.is_object() || !c.contains("rel") || !c["rel"].is_string() || !c.contains("exit") || !c["exit"].is_number_integer())
            throw InputError(path + ": a case without 'rel' and 'exit'");
        const std::string rel = c["rel"].get<std::string>();
        // The bundle is the shard folder's own sub-folder named by the case: no absolute
        // path and no '..' can take merge outside the folder it was given.
        const fs::path rp(rel);
        if (rel.empty() || rp.is_absolute() || std::any_of(rp.begin(), rp.end(), [](const fs::path &x) { return x == ".." || x == "."; }))
            throw InputError(path + ": case '" + rel + "' is not a path under the suite");
        sh.results.push_back({c.value("case", rel), rel, folder + "/" + rel, c["exit"].get<int>(), c.value("wall_s", 0.0)});
    }
    return sh;
}
}  // namespace

namespace {
// The exit code a bundle's own verdict.json gives, or -1 if it has none that can be read.
int verdict_code(const std::string &bundle) {
    std::ifstream in(bundle + "/verdict.json");
    if (!in) return -1;
    const nlohmann::json v = nlohmann::json::parse(in, nullptr, false);
    if (!v.is_object() || !v.contains("pass") || !v["pass"].is_boolean()) return -1;
    if (v.contains("harness_error") && !v["harness_error"].is_null()) return kHarnessError;
    return v["pass"].get<bool>() ? kPass : kFail;
}

std::string file_sha256(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return sha256_hex(data);
}

}  // namespace

std::string check_shards(const std::vector<Shard> &shards) {
    const ShardInfo &first = shards.front().info;
    std::vector<int> seen(first.count + 1, 0);
    for (const auto &sh : shards) {
        const ShardInfo &i = sh.info;
        const std::string where = sh.folder + ": ";
        if (i.kind != first.kind) return where + "a " + i.kind + " shard merged with " + first.kind + " shards";
        if (i.count != first.count) return where + "one of " + std::to_string(i.count) + " shards, the others of " + std::to_string(first.count);
        if (i.suite_cases != first.suite_cases || i.suite_digest != first.suite_digest)
            return where + "ran another suite (its case list or case files differ from " + shards.front().folder + "'s)";
        if (i.allow_unsealed != first.allow_unsealed) return where + "gated with another --allow-unsealed";
        if (i.board != first.board) return where + "ran on board '" + i.board + "', the others on '" + first.board + "'";
        if (i.coverage != first.coverage)
            return where + (i.coverage ? "recorded coverage (--coverage), " : "recorded no coverage, ") + shards.front().folder +
                   (first.coverage ? " did" : " did not");
        if (i.profile_function != first.profile_function || !same_limits(i.coverage_limits, first.coverage_limits))
            return where + "recorded coverage with another --profile-function or other --coverage-criteria than " + shards.front().folder;
        if (i.image_sha256 != first.image_sha256 || i.flash_sha256 != first.flash_sha256)
            return where + "gated another image (sha256 " + i.image_sha256 + ", not " + first.image_sha256 + ")";
        if (i.index < 1 || i.index > i.count) return where + "shard index " + std::to_string(i.index) + " out of 1.." + std::to_string(i.count);
        if (++seen[i.index] > 1) return where + "shard " + std::to_string(i.index) + "/" + std::to_string(i.count) + " given twice";
        // Its cases must be exactly its slice of the suite.
        std::vector<std::string> expect, got;
        for (size_t k = i.index - 1; k < i.suite_cases.size(); k += i.count) expect.push_back(i.suite_cases[k]);
        for (const auto &r : sh.results) got.push_back(r.rel);
        if (got != expect)
            return where + "holds " + std::to_string(got.size()) + " cases, not its slice of " + std::to_string(expect.size()) +
                   " (a case missing, added or renamed)";
        for (const auto &r : sh.results) {
            const int v = verdict_code(r.bundle);
            if (v < 0 && r.code != kHarnessError) return where + r.rel + ": no readable verdict.json for a case marked " + verdict_word(r.code);
            if (v >= 0 && v != r.code)
                return where + r.rel + ": suite.json says " + verdict_word(r.code) + ", its verdict.json says " + verdict_word(v);
            if (first.kind == "gate" && r.code != kHarnessError && file_sha256(r.bundle + "/image.bin") != first.flash_sha256)
                return where + r.rel + ": its image.bin is not the gated image";
        }
    }
    for (unsigned k = 1; k <= first.count; ++k)
        if (!seen[k]) return "shard " + std::to_string(k) + "/" + std::to_string(first.count) + " is missing";
    return "";
}

}  // namespace hil
