// SPDX-License-Identifier: MIT
// The hil commands that run many cases (cli_suite.cpp), and what the CLI's parts share.
#pragma once
#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace hil {

// Exit codes: the contract with ctest and CI.
enum Exit : int { kPass = 0, kFail = 1, kHarnessError = 2, kUsage = 64 };

// What the command line asked for, run once every option is parsed and checked.
using Action = std::function<int()>;

// suite, gate, merge, sweep and search as commands of `hil`; the chosen one sets `chosen`.
void add_suite_commands(CLI::App &hil, Action &chosen);

}  // namespace hil
