// SPDX-License-Identifier: MIT
// Coverage criteria as a case writes them (criteria: coverage: ...) and as `hil gate
// --coverage-criteria FILE` reads them (a file holding the same `coverage:` mapping):
//   coverage:
//     lines_pct: {min: 80}            # the image: lines, branches (taken and not taken), functions
//     branches_pct: {min: 60}
//     functions_pct: {min: 90}
//     files: {firmware/src/param_store.cpp: {lines_pct: {min: 100}}}   # a path ending so
//     functions: {"param_store::decode": {lines_pct: {min: 100}, branches_pct: {min: 100}}}
#pragma once
#include <string>
#include <vector>

#include "coverage.hpp"
#include "yaml_reader.hpp"

namespace hil {

std::vector<CoverageLimit> load_coverage_limits(const Reader &r, const YAML::Node &coverage);
// A file holding `coverage: {...}`; throws InputError naming its line.
std::vector<CoverageLimit> load_coverage_limits_file(const std::string &path);
// The criterion's syntax, for docs/CASES.md.
const char *coverage_criteria_doc();

}  // namespace hil
