// SPDX-License-Identifier: MIT
// The hil command line on CLI11: shared options, validators, help layout, usage errors.
#include "cli_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "board_file.hpp"

namespace fs = std::filesystem;

namespace hil {
namespace {

// The whole text as a base-10 integer.
bool whole_integer(const std::string &text, long &value) {
    const char *end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    return !text.empty() && error == std::errc() && stop == end;
}

// The usage line first, then what the command does, its arguments, options, commands and
// closing text (CLI11 puts the description first).
class HelpLayout : public CLI::Formatter {
  public:
    HelpLayout() {
        column_width(28);
        label("Usage", "usage");
        label("OPTIONS", "options");
        label("SUBCOMMAND", "COMMAND");
        label("Positionals", "arguments");
        label("REQUIRED", "(required)");
    }
    // An argument's name says what it is (CASE.yaml, BUNDLE_DIR), the usage line whether it is optional.
    std::string make_option_opts(const CLI::Option *opt) const override {
        return opt->nonpositional() ? CLI::Formatter::make_option_opts(opt) : std::string();
    }
    std::string make_help(const CLI::App *app, std::string name, CLI::AppFormatMode mode) const override {
        if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
        const std::string footer = make_footer(app);
        return make_usage(app, name) + make_description(app) + make_positionals(app) + make_groups(app, mode) +
               make_subcommands(app, mode) + (footer.empty() ? "" : "\n" + footer);
    }
};

constexpr const char *kOptionsGroup = "options";

// The message of a usage error: the arguments nothing took (an unknown option, an unknown
// command, one argument too many) if there are any, since a missing option or value is often
// their consequence; otherwise CLI11's, which names the option.
std::string usage_problem(const CLI::App &hil, const CLI::App &cmd, const CLI::ParseError &e) {
    const std::vector<std::string> extra = hil.remaining(true);
    const bool no_command = &cmd == &hil;
    if (extra.empty()) return no_command ? "no command given" : e.what();
    std::string why;
    for (const std::string &a : extra) {
        why += why.empty() ? "" : "; ";
        if (a.size() > 1 && a[0] == '-') why += "unknown option " + a;
        else why += no_command ? "unknown command '" + a + "'" : "unexpected argument " + a;
    }
    return why;
}

int usage_error(const CLI::App &hil, const CLI::ParseError &e) {
    const std::vector<CLI::App *> named = hil.get_subcommands();
    const CLI::App &cmd = named.empty() ? hil : *named.front();
    const std::string name = named.empty() ? hil.get_name() : hil.get_name() + " " + cmd.get_name();
    std::string usage = HelpLayout().make_usage(&cmd, name);
    while (!usage.empty() && usage.back() == '\n') usage.pop_back();
    std::fprintf(stderr, "%s: %s\n%s (%s --help for more)\n", name.c_str(), usage_problem(hil, cmd, e).c_str(), usage.c_str(),
                 name.c_str());
    return kUsage;
}

}  // namespace

CLI::Validator integer_in(long lo, long hi) {
    const std::string range = std::to_string(lo) + ".." + std::to_string(hi);
    return CLI::Validator(
        [lo, hi, range](std::string &text) {
            long v = 0;
            return whole_integer(text, v) && v >= lo && v <= hi ? std::string() : text + " not in " + range;
        },
        "", "integer_in");
}

CLI::Validator integer_one_of(std::vector<long> allowed) {
    std::string set;
    for (const long a : allowed) set += (set.empty() ? "{" : ", ") + std::to_string(a);
    set += "}";
    return CLI::Validator(
        [allowed, set](std::string &text) {
            long v = 0;
            const bool ok = whole_integer(text, v) && std::find(allowed.begin(), allowed.end(), v) != allowed.end();
            return ok ? std::string() : text + " not in " + set;
        },
        "", "integer_one_of");
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string &text) {
            char *end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return !text.empty() && *end == '\0' && std::isfinite(v) ? std::string() : text + " is not a finite number";
        },
        "", "finite_number");
}

bool parse_shard(const std::string &text, ShardSlice &slice) {
    unsigned i = 0, n = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%u/%u%c", &i, &n, &tail) != 2 || n == 0 || i == 0 || i > n || n > kMaxShards) return false;
    slice = {i, n};
    return true;
}

CLI::App *add_command(CLI::App &hil, const char *name, const char *summary, const char *details) {
    CLI::App *cmd = hil.add_subcommand(name, summary);
    cmd->group("commands");
    cmd->footer(details);
    cmd->get_help_ptr()->group(kOptionsGroup);
    return cmd;
}

void when_chosen(CLI::App *cmd, Action &chosen, Action run) {
    cmd->callback([&chosen, run = std::move(run)] { chosen = run; });
}

CLI::Option *add_case(CLI::App &cmd, std::string &case_path) {
    return cmd.add_option("CASE.yaml", case_path, "the case file")->required();
}

CLI::Option *add_out(CLI::App &cmd, std::string &out, const char *kind, const std::string &what) {
    return cmd.add_option("--out", out, what)->type_name(kind);
}

CLI::Option *add_fast_forward(CLI::App &cmd, std::string &on_off) {
    return cmd
        .add_option("--fast-forward", on_off,
                    "on (default): a polling loop whose iteration changes nothing runs forward to the\n"
                    "next event in QEMU, counted as executed: the same bundle, faster; off: every\n"
                    "instruction is run (to compare, or to rule it out). Off by itself under\n"
                    "--coverage and a debugger's breakpoints")
        ->type_name("on|off")
        ->check(CLI::IsMember({"on", "off"}));
}

CLI::Option *add_jobs(CLI::App &cmd, unsigned &jobs) {
    return cmd.add_option("--jobs", jobs, "cases run at once, 1.." + std::to_string(kMaxJobs) + " (default: all cores)")
        ->type_name("N")
        ->check(integer_in(1, kMaxJobs));
}

CLI::Option *add_shard(CLI::App &cmd, ShardSlice &slice) {
    const CLI::Validator shard(
        [](std::string &text) {
            ShardSlice s;
            return parse_shard(text, s) ? std::string() : text + " is not i/n with 1 <= i <= n <= " + std::to_string(kMaxShards);
        },
        "", "shard");
    return cmd
        .add_option_function<std::string>(
            "--shard", [&slice](const std::string &text) { parse_shard(text, slice); },
            "only the i-th of n interleaved slices of the sorted cases,\nfor a CI matrix (hil merge joins them)")
        ->type_name("i/n")
        ->check(shard);
}

CLI::Option *add_board(CLI::App &cmd, std::string &board, const std::string &what) {
    const CLI::Validator board_ref(
        [](std::string &ref) {
            return is_preset_name(ref) || fs::is_regular_file(ref)
                       ? std::string()
                       : ref + " is neither a board name (boards/NAME.yaml) nor a board file";
        },
        "", "board");
    return cmd.add_option("--board", board, what)->type_name("NAME|FILE")->check(board_ref);
}

void set_up_hil(CLI::App &hil, const char *version, const char *footer) {
    hil.formatter(std::make_shared<HelpLayout>());
    hil.footer(footer);
    hil.require_subcommand(1);
    // An option given twice keeps its last value, as scripts that append to a command line expect.
    hil.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)->group(kOptionsGroup);
    hil.set_help_flag("-h,--help", "print this help and exit");
    hil.set_version_flag("--version", version, "print the version and exit");
}

void add_help_command(CLI::App &hil, Action &chosen) {
    auto topic = std::make_shared<std::string>();
    CLI::App *cmd = add_command(hil, "help", "this list, or a command's help: hil help COMMAND");
    const CLI::Validator known(
        [&hil](std::string &name) {
            for (const CLI::App *c : hil.get_subcommands({}))
                if (c->get_name() == name) return std::string();
            return "unknown command '" + name + "'";
        },
        "", "command");
    cmd->add_option("COMMAND", *topic, "the command whose help to show")->check(known);
    when_chosen(cmd, chosen, [&hil, topic] {
        // hil.help() would show the help of the command chosen, `help` itself.
        const CLI::App *about = topic->empty() ? &hil : hil.get_subcommand(*topic);
        std::fputs(about->get_formatter()->make_help(about, topic->empty() ? "hil" : "hil " + *topic, CLI::AppFormatMode::Normal).c_str(),
                   stdout);
        return kPass;
    });
}

int run_command_line(CLI::App &hil, const Action &chosen, int argc, char **argv) {
    if (argc < 2) {  // no command: the list of them, as a usage error
        std::fputs(hil.help().c_str(), stderr);
        return kUsage;
    }
    try {
        hil.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        return e.get_exit_code() == 0 ? hil.exit(e) : usage_error(hil, e);  // --help and --version print to stdout
    }
    return chosen();
}

}  // namespace hil
