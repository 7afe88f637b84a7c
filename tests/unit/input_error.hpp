// SPDX-License-Identifier: MIT
// For tests of bad input: the InputError message a call throws ("" if none), and the
// project's rig presets.
#pragma once
#include <functional>
#include <string>

#include "case_file.hpp"

inline std::string error_of(const std::function<void()> &f) {
    try {
        f();
    } catch (const hil::InputError &e) {
        return e.what();
    }
    return "";
}

inline std::string rigs() { return std::string(HIL_SOURCE_DIR) + "/cases/rigs"; }
