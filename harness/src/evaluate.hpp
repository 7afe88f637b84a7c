// SPDX-License-Identifier: MIT
// Evaluation: a pure function of the bundle (trace.csv, events.tsv,
// status.json) and the case's criteria -> metrics.json, verdict.json, junit.xml.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "case_file.hpp"

namespace hil {

constexpr double kLoopPeriodS = 0.005;  // the controller's period T (controller.md)

// Response and timing metrics of a finished run.
nlohmann::json compute_metrics(const std::string &bundle_dir, const Case &c);
struct Verdict {
    bool pass = false;
    nlohmann::json json;
};
Verdict judge(const nlohmann::json &metrics, const std::string &console, const Case &c);
// Writes metrics.json, verdict.json and junit.xml; returns the verdict.
Verdict evaluate_bundle(const std::string &bundle_dir, const Case &c);
// A harness error still leaves a verdict and a JUnit file naming the cause.
void write_error_verdict(const std::string &bundle_dir, const Case &c, const std::string &error);

}  // namespace hil
