// SPDX-License-Identifier: MIT
// The regular expressions of console and events criteria, through RE2: matching takes
// time linear in the text, whatever the pattern (no backtracking), in bounded memory.
#pragma once
#include <memory>
#include <string>

namespace re2 {
class RE2;
}

namespace hil {

// RE2 syntax (https://github.com/google/re2/wiki/Syntax: no backreferences, no lookaround),
// multi-line: ^ and $ match at each line's start and end. False and why for a bad one.
bool valid_pattern(const std::string &pattern, std::string &why);

class Pattern {
public:
    explicit Pattern(const std::string &pattern);  // throws std::runtime_error for a bad one
    ~Pattern();
    bool found_in(const std::string &text) const;  // anywhere in text

private:
    std::unique_ptr<re2::RE2> re_;
};

}  // namespace hil
