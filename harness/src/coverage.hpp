// SPDX-License-Identifier: MIT
// Firmware coverage of the unmodified image (issue 19): what the TCG plugin
// (emulator/plugins/hil_coverage.c) saw executed, mapped onto the ELF's functions, files and
// lines through its DWARF (libdw, elfutils), and written as an lcov tracefile (coverage.info,
// for lcov and genhtml), coverage.json (the bench's own record: per function, per file, the
// profile and the stack depth), profile.folded (collapsed stacks) and profile.svg (a flame graph).
#pragma once
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hil {

// What the plugin wrote (coverage.raw): TBs with their execution counts, the conditional
// branches that end TBs with taken / not taken, the SP-relative stores with the lowest address.
struct RawCoverage {
    struct Tb { uint64_t start, end, execs; };
    struct Branch { uint64_t addr, target, taken, not_taken, unresolved; };
    struct SpStore { uint64_t insn, lowest, count; };
    // The call paths of the plugin's shadow call stack: a tree from the reset entry, each
    // node a call ('c') or an exception entry ('x') with its entry address and the lowest
    // SP-relative store made while innermost (UINT64_MAX: none); per node and TB the executions,
    // overall and in the worst activation of the focus function.
    struct PathNode { uint32_t id, parent; uint64_t entry; char kind; uint64_t lowest; };
    struct PathCount { uint32_t node; uint64_t start, end, execs, worst; };
    std::vector<Tb> tbs;
    std::vector<Branch> branches;
    std::vector<SpStore> stores;
    std::vector<PathNode> nodes;
    std::vector<PathCount> path_counts;
    uint64_t focus = 0, focus_activations = 0, focus_worst_instructions = 0;  // focus 0: none asked
    uint64_t unmatched_returns = 0, stack_overflows = 0, exceptions = 0, resets = 0, focus_abandoned = 0;
};
// Throws InputError naming the file and line of anything it does not expect (a run killed
// before QEMU's exit leaves no "end" line).
RawCoverage read_raw_coverage(const std::string &path);

// A conditional branch of the image (B<cond>, the only one of ARMv6-M) on its source line.
// taken / not_taken: -1 if the branch never executed (lcov's "-").
struct CovBranch {
    std::string file;
    unsigned line = 0;
    unsigned block = 0;  // the branch's index among the branches of its line, by address
    uint64_t addr = 0;
    int64_t taken = -1, not_taken = -1;
};
struct CovLine {
    std::string file;
    unsigned line = 0;
    uint64_t count = 0;  // the most any instruction of the line executed
};
struct CovFunction {
    std::string symbol;  // as linked (mangled): lcov's FN name
    std::string name;    // demangled, without parameters (FailsafeMonitor::check)
    std::string pretty;  // demangled with parameters
    std::string file;    // of its entry instruction ("" if it has no source line: newlib, libgcc)
    unsigned line = 0;
    uint64_t addr = 0, size = 0;
    uint64_t entries = 0;       // executions of its entry instruction
    uint64_t instructions = 0;  // instructions executed inside it (its self cost)
    int64_t stack_bytes = -1;   // deepest stack reached by its own SP-relative stores (-1: none seen)
    std::vector<CovLine> lines;  // its instructions' lines (an inlined header's too)
    std::vector<CovBranch> branches;
};
// One call path (frames from the reset entry, outermost first, each a function's demangled
// name; an exception entry's frame is its handler's): instructions executed in its innermost
// frame, those of the worst focus activation, and the deepest stack its own stores reached.
struct CallPath {
    std::vector<std::string> frames;
    uint64_t instructions = 0, worst_instructions = 0;
    int64_t stack_bytes = -1;  // _estack - the lowest SP-relative store while innermost; -1: none
};
struct Coverage {
    std::string image;  // the ELF mapped
    uint64_t instructions = 0;          // every instruction executed (in the image or not)
    uint64_t outside_image = 0;         // executed at addresses the ELF has no code at
    uint64_t unresolved_branches = 0;   // a branch TB followed by neither successor (an exception between)
    uint64_t stack_top = 0;             // _estack; 0 if the ELF has none
    uint64_t stack_bottom = 0;          // _sstack, the lowest address the stack may reach; 0 if none
    int64_t stack_deepest_bytes = -1;   // _estack - the lowest SP-relative store
    std::string stack_deepest_in;       // the function that made it
    std::vector<CovFunction> functions;           // by address; those with no file are in the profile, not the shares
    std::map<std::string, std::vector<CovLine>> files;      // every line with code, by file
    std::map<std::string, std::vector<CovBranch>> file_branches;
    std::vector<CallPath> call_paths;    // sorted by frames
    std::string focus;                   // the function whose worst activation is profiled ("" none)
    uint64_t focus_activations = 0, focus_worst_instructions = 0;
    uint64_t focus_abandoned = 0;        // activations a reset cut short (not judged)
    uint64_t unmatched_returns = 0;      // returns the shadow stack could not pair with a call
};

// Maps the plugin's counts onto the ELF (throws InputError for an ELF without DWARF lines).
// focus_name: the name the focus address was given by (reported as is).
Coverage map_coverage(const std::string &elf_path, const RawCoverage &raw, const std::string &focus_name = "");

// What the plugin needs of the image: the exception handlers' entries (the vector table's
// words 2.. that point into the image's code), the reset handler's and a function's entry by name (demangled
// without parameters, or as linked); throws InputError naming the functions it knows if none.
std::vector<uint64_t> exception_entries(const std::vector<uint8_t> &flash);
uint64_t reset_entry(const std::vector<uint8_t> &flash);  // vector 1's handler; 0 if none in the image
uint64_t function_entry(const std::string &elf_path, const std::string &name);
// GCC's Thumb-1 switch helpers in the image (__gnu_thumb1_case_sqi, _uqi, _shi, _uhi, _si):
// called by BL, they return to the computed case, not to their return address.
std::vector<uint64_t> switch_helpers(const std::string &elf_path);

// The lcov tracefile (TN, SF, FN, FNDA, FNF, FNH, DA, LF, LH, BRDA, BRF, BRH, end_of_record).
std::string lcov_tracefile(const Coverage &c, const std::string &test_name);
nlohmann::json coverage_json(const Coverage &c);
Coverage coverage_from_json(const nlohmann::json &j);  // throws InputError
// Several runs' coverage as one: counts summed per file line, branch and function.
Coverage merge_coverage(const std::vector<Coverage> &runs);

// Shares: found, hit and hit/found in %, for the image, a file (a path ending in `file` at a
// '/') or a function (by its demangled name with or without parameters, or its symbol).
struct Share {
    uint64_t found = 0, hit = 0;
    double pct() const { return found ? 100.0 * static_cast<double>(hit) / static_cast<double>(found) : 100.0; }
};
struct CoverageSummary {
    Share lines, branches, functions;
    std::vector<std::string> uncovered;  // "file:line", "file:line branch taken|not taken", "function NAME"
};
// scope_kind: "" (the image), "file" or "function"; false if no file or function matches.
bool coverage_summary(const Coverage &c, const std::string &scope_kind, const std::string &scope, CoverageSummary &out);

// A coverage criterion of a case (criteria: coverage: ...) or of `hil gate --coverage-criteria`.
struct CoverageLimit {
    std::string share;       // lines_pct | branches_pct | functions_pct
    std::string scope_kind;  // "" | file | function
    std::string scope;
    double min = 0;
    int line = 0;  // in the file it came from
};
// Each limit against the coverage: rows as verdict.json's criteria (name, measured, limit,
// pass, message with the uncovered lines).
nlohmann::json judge_coverage(const Coverage &c, const std::vector<CoverageLimit> &limits);

// Writes coverage.info, coverage.json, profile.folded and profile.svg (and, with a focus,
// profile_worst.folded and profile_worst.svg) into `dir`, and the
// HTML report (genhtml) into dir/coverage_html; returns genhtml's complaint, "" if it ran.
std::string write_coverage_files(const std::string &dir, const Coverage &c, const std::string &test_name,
                                 unsigned instruction_ns, bool html = true);
// genhtml over dir/coverage.info into dir/coverage_html; "" or why not.
std::string run_genhtml(const std::string &dir, const std::string &title);

}  // namespace hil
