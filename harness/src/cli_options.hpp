// SPDX-License-Identifier: MIT
// The hil command line on CLI11: the options several commands share, defined once each so
// that --out, --jobs, --shard and --board are spelt, shown and checked alike;
// the validators; the help layout; usage errors (named after the option, exit 64).
#pragma once
#include <CLI/CLI.hpp>
#include <array>
#include <string>
#include <vector>

#include "cli.hpp"

namespace hil {

constexpr unsigned kMaxJobs = 64;
constexpr unsigned kMaxShards = 10000;
// hil run --instruction-ns and hil sweep: a guest instruction's cost; 32 ns is the nominal 48 MHz.
constexpr std::array<unsigned, 4> kInstructionNs = {32, 64, 128, 256};

// Validators. Each returns "" or why the text fails; CLI11 puts the option's name before
// it ("--jobs: 65 not in 1..64") and the command line puts the command's before that.
CLI::Validator integer_in(long lo, long hi);               // "65 not in 1..64"
CLI::Validator integer_one_of(std::vector<long> allowed);  // "48 not in {32, 64, 128, 256}"
CLI::Validator finite_number();                            // a decimal number, not inf or nan

// One slice of a sorted case list: `--shard i/n` keeps cases i-1, i-1+n, ... (1 <= i <= n).
struct ShardSlice {
    unsigned index = 1, count = 1;
};
bool parse_shard(const std::string &text, ShardSlice &slice);

// A command of `hil`: `summary` is its line in `hil --help`, `details` closes its own help.
CLI::App *add_command(CLI::App &hil, const char *name, const char *summary, const char *details = "");
// `run` is what the command line asks for when it names `cmd` and every check passed.
void when_chosen(CLI::App *cmd, Action &chosen, Action run);

// The shared arguments and options; `what` is the help line (a command's own default, say).
CLI::Option *add_case(CLI::App &cmd, std::string &case_path);
CLI::Option *add_out(CLI::App &cmd, std::string &out, const char *kind, const std::string &what);
CLI::Option *add_jobs(CLI::App &cmd, unsigned &jobs);
CLI::Option *add_shard(CLI::App &cmd, ShardSlice &slice);
CLI::Option *add_board(CLI::App &cmd, std::string &board, const std::string &what);
CLI::Option *add_fast_forward(CLI::App &cmd, std::string &on_off);

// The top level: the help layout, its help and version flags, the closing text of its help.
void set_up_hil(CLI::App &hil, const char *version, const char *footer);
// `hil help [COMMAND]`; add it last, after the commands it names.
void add_help_command(CLI::App &hil, Action &chosen);
// Parses argv and runs what it chose: --help and --version exit 0, every usage error 64.
int run_command_line(CLI::App &hil, const Action &chosen, int argc, char **argv);

}  // namespace hil
