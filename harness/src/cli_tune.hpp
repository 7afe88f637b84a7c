// SPDX-License-Identifier: MIT
// hil tune: derivative-free constrained optimisation of firmware parameters over `hil run`s
// (NLopt's COBYLA, multi-start); its option parsing, exposed for the unit tests.
#pragma once
#include <string>
#include <vector>

#include "cli.hpp"

namespace hil {

// --vary NAME=LO..HI: a firmware parameter searched over [LO, HI].
struct TuneVary {
    std::string name;
    std::string lo_text, hi_text;  // as given: the box's corners run with these digits
    double lo = 0, hi = 0;
};
// --subject-to METRIC<=X (or METRIC>=X): a constraint on a metric of every run.
struct TuneConstraint {
    std::string metric;
    bool at_most = true;  // <=; false: >=
    double bound = 0;
    std::string text() const;  // "overshoot_pct<=5"
};

// Each returns "" or why the text is not one (the command line puts the option's name before it).
std::string parse_vary(const std::string &text, TuneVary &v);
std::string parse_constraint(const std::string &text, TuneConstraint &c);
// A metric hil tune can read from metrics.json: a criterion's metric (docs/CASES.md), a number.
std::string check_tune_metric(const std::string &metric);

// `hil tune` as a command of `hil`.
void add_tune_command(CLI::App &hil, Action &chosen);

}  // namespace hil
