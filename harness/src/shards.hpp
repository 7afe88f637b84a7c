// SPDX-License-Identifier: MIT
// What a suite or gate shard records (OUT/suite.json) and how `hil merge` checks it,
// fail-closed: one suite, one image, every slice exactly once, every verdict backed by
// the case's own bundle.
#pragma once
#include <string>
#include <vector>

#include "coverage.hpp"

namespace hil {

// One case's run in a suite: its file, its path under the suite folder without ".yaml"
// (which names its bundle folder), the bundle, and the exit code of its `hil run`.
struct CaseResult {
    std::string file, rel, bundle;
    int code = -1;
    double wall_s = 0;
};

// "pass", "fail" or "error" for an exit code.
const char *verdict_word(int code);

// What a shard ran, as merge checks it: the whole suite (its case list and digest), the
// slice, and for a gate the image.
struct ShardInfo {
    std::string kind = "suite";  // suite | gate
    std::string dir;
    std::vector<std::string> suite_cases;  // every case's rel, sorted
    std::string suite_digest;
    std::string board;  // --board ("": each case's own)
    unsigned index = 1, count = 1;
    std::string image, image_sha256, flash_sha256;  // gate
    std::string trailer;          // gate: "" if the image's trailer matches it, else what is wrong
    bool allow_unsealed = false;  // gate: an image without a matching trailer may still pass
    // --coverage: every case recorded firmware coverage; merge merges the bundles' and judges
    // the gate's coverage limits on the whole suite (a shard of several leaves them to it).
    bool coverage = false;
    std::string profile_function;
    std::vector<CoverageLimit> coverage_limits;
};

// The exit code once the gate's trailer check is counted: an image without a trailer
// that matches it does not pass, unless allowed.
int with_trailer(int code, const ShardInfo &info);

// A shard folder's suite.json, checked: every field merge relies on, of the right type.
// Throws InputError naming the folder and the field.
struct Shard {
    std::string folder;
    ShardInfo info;
    std::vector<CaseResult> results;
};

// Throws InputError naming the file and the field at fault.
Shard read_shard(const std::string &folder);
// suite.json's "coverage" for a run that recorded it (read back by read_shard).
nlohmann::json shard_coverage_json(const ShardInfo &info);
// The first reason the shards do not make one trustworthy result, or "".
std::string check_shards(const std::vector<Shard> &shards);

}  // namespace hil
