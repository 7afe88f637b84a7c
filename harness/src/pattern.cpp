// SPDX-License-Identifier: MIT
#include "pattern.hpp"

#include <re2/re2.h>

#include <stdexcept>

namespace hil {
namespace {
constexpr int64_t kMaxPatternMemory = 8 << 20;  // bytes for RE2's compiled program and DFA cache

RE2::Options options() {  // RE2 syntax, UTF-8 text
    RE2::Options o;
    o.set_log_errors(false);
    o.set_max_mem(kMaxPatternMemory);
    return o;
}
}  // namespace

// Multi-line: console text and the event log are read a line at a time, so ^ and $ match
// at the start and end of every line.
std::string multiline(const std::string &pattern) { return "(?m)" + pattern; }

bool valid_pattern(const std::string &pattern, std::string &why) {
    const RE2 re(multiline(pattern), options());
    if (re.ok()) return true;
    why = re.error();
    return false;
}

Pattern::Pattern(const std::string &pattern) : re_(std::make_unique<RE2>(multiline(pattern), options())) {
    if (!re_->ok()) throw std::runtime_error("bad regular expression /" + pattern + "/: " + re_->error());
}

Pattern::~Pattern() = default;

bool Pattern::found_in(const std::string &text) const { return RE2::PartialMatch(text, *re_); }

}  // namespace hil
