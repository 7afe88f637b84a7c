// SPDX-License-Identifier: MIT
// Statistics over a campaign (the instances of one case matrix): per metric the pass
// fraction, min, p50/p95/p99 (nearest rank), max, mean and the worst with the instance
// that gave it; the campaign criteria judged on them; OUT/campaign.json, campaign.md,
// campaign.html (tables and distribution plots) and each failed instance as a case file.
// Everything is read from the instances' bundles, so a merge of shards gives the same
// bytes as one unsharded run.
#pragma once
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_matrix.hpp"
#include "shards.hpp"

namespace hil {

struct Case;

// Where a suite writes its campaigns' failed instances, each a case file: OUT/failed_instances/REL@K.yaml.
constexpr const char *kFailedInstancesDir = "failed_instances";

// What an instance's bundle records of its campaign (BUNDLE/instance.json): its index and
// values, and the campaign's metrics and criteria, identical in every instance.
nlohmann::json instance_record(const CaseMatrix &m, const MatrixInstance &inst, const Case &c);

// The suite's campaigns: each result whose rel ends in @K and whose bundle has an
// instance.json belongs to the campaign named by its rel without @K.
struct CampaignOutcome {
    std::vector<bool> member;                 // per result: an instance of a campaign
    std::map<std::string, int> codes;         // per campaign: kPass, kFail or kHarnessError
    std::vector<std::string> lines;           // one summary line per campaign
};
// Judges the campaigns of `results` and writes their files into `out`. whole: the results
// are the whole suite (not one shard of it); a shard's campaigns are judged at merge and
// count here only by their harness errors.
CampaignOutcome judge_campaigns(const std::string &out, const std::vector<CaseResult> &results, bool whole);

// Nearest-rank percentile of ascending values: the value at rank ceil(p n / 100), 1-based.
double nearest_rank(const std::vector<double> &ascending, unsigned p);

}  // namespace hil
