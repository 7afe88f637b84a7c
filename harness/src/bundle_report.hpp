// SPDX-License-Identifier: MIT
// What a bundle's evaluation (evaluate.hpp, pure) leaves in the bundle: metrics.json,
// verdict.json, junit.xml, console.txt if the run wrote none, the plots (response.svg,
// model_fit.svg, latency.svg) and report.html, the one page over them.
#pragma once
#include <string>

#include "evaluate.hpp"

namespace hil {

// Evaluates the bundle and writes those files; returns the verdict.
Verdict evaluate_bundle(const std::string &bundle_dir, const Case &c);
// A harness error still leaves a verdict and a JUnit file naming the cause.
void write_error_verdict(const std::string &bundle_dir, const Case &c, const std::string &error);

}  // namespace hil
