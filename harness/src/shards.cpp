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
