// SPDX-License-Identifier: MIT
// The image side of coverage: the ELF's code decoded instruction by instruction (Thumb,
// ARMv6-M ARM section A5; code and literal pools told apart by the ARM ELF mapping symbols
// $t and $d, ELF for the ARM Architecture 5.5.5), its functions from the symbol table, its
// lines from the DWARF line tables (libdw), and the plugin's counts mapped onto them.
#include <cxxabi.h>
#include <dwarf.h>
#include <elfutils/libdw.h>
#include <fcntl.h>
#include <gelf.h>
#include <libelf.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <tuple>

#include "coverage.hpp"
#include "yaml_reader.hpp"  // InputError

namespace fs = std::filesystem;

namespace hil {
namespace {

// ARMv6-M executes from the flash alias at 0 too (RM0091 2.5, boot from main flash): an
// address there is the same instruction at 0x08000000 + offset.
constexpr uint64_t kFlashBase = 0x08000000, kFlashAliasEnd = 0x00200000;
uint64_t flash_address(uint64_t a) { return a < kFlashAliasEnd ? a + kFlashBase : a; }

struct Insn {
    uint64_t addr;
    unsigned size;
    bool cond_branch;
};

struct LineRange {
    uint64_t start, end;
    unsigned file;
    unsigned line;
};

struct ElfSymbol {
    uint64_t addr, size;
    std::string name;
};

struct ImageCode {
    std::map<uint64_t, std::pair<std::string, unsigned>> declared;  // a function's address -> its DW_AT_decl_file, decl_line
    std::vector<Insn> insns;  // by address
    std::vector<LineRange> ranges;  // by start
    std::vector<std::string> file_names;
    std::vector<ElfSymbol> functions;  // by address, one per address
    uint64_t stack_top = 0, stack_bottom = 0, ram_start = 0x20000000;
};

// A 16-bit Thumb halfword that starts a 32-bit instruction: 0b11101, 0b11110, 0b11111 (A5.1).
bool starts_32bit(uint16_t hw) { return (hw >> 11) >= 0x1D; }
// B<cond> T1 (A6.7.10): 1101 cccc iiiiiiii with cccc not 1110 (UDF) or 1111 (SVC).
bool is_cond_branch(uint16_t hw) { return (hw & 0xF000u) == 0xD000u && ((hw >> 8) & 0xFu) < 0xEu; }

struct ElfFile {
    int fd = -1;
    Elf *elf = nullptr;
    Dwarf *dwarf = nullptr;
    ~ElfFile() {
        if (dwarf) dwarf_end(dwarf);
        if (elf) elf_end(elf);
        if (fd >= 0) close(fd);
    }
};

void read_symbols(Elf *elf, ImageCode &code, std::map<size_t, std::vector<std::pair<uint64_t, bool>>> &mapping) {
    Elf_Scn *scn = nullptr;
    while ((scn = elf_nextscn(elf, scn)) != nullptr) {
        GElf_Shdr sh;
        if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_SYMTAB || sh.sh_entsize == 0) continue;
        Elf_Data *data = elf_getdata(scn, nullptr);
        if (!data) continue;
        const size_t n = sh.sh_size / sh.sh_entsize;
        for (size_t i = 0; i < n; ++i) {
            GElf_Sym sym;
            if (!gelf_getsym(data, static_cast<int>(i), &sym)) continue;
            const char *name = elf_strptr(elf, sh.sh_link, sym.st_name);
            if (!name) continue;
            if (name[0] == '$' && (name[1] == 't' || name[1] == 'd' || name[1] == 'a') && (name[2] == '\0' || name[2] == '.'))
                mapping[sym.st_shndx].push_back({sym.st_value & ~1ull, name[1] == 't'});
            else if (GELF_ST_TYPE(sym.st_info) == STT_FUNC && sym.st_size > 0)
                code.functions.push_back({flash_address(sym.st_value & ~1ull), sym.st_size, name});
            else if (std::strcmp(name, "_estack") == 0)
                code.stack_top = sym.st_value;
            else if (std::strcmp(name, "_sstack") == 0)
                code.stack_bottom = sym.st_value;
            else if (std::strcmp(name, "_ram_start") == 0)
                code.ram_start = sym.st_value;
        }
    }
    std::sort(code.functions.begin(), code.functions.end(), [](const ElfSymbol &a, const ElfSymbol &b) {
        return std::tie(a.addr, a.name) < std::tie(b.addr, b.name);
    });
    code.functions.erase(std::unique(code.functions.begin(), code.functions.end(),
                                     [](const ElfSymbol &a, const ElfSymbol &b) { return a.addr == b.addr; }),
                         code.functions.end());
}

void decode_code(Elf *elf, ImageCode &code, std::map<size_t, std::vector<std::pair<uint64_t, bool>>> &mapping) {
    Elf_Scn *scn = nullptr;
    while ((scn = elf_nextscn(elf, scn)) != nullptr) {
        GElf_Shdr sh;
        if (!gelf_getshdr(scn, &sh) || sh.sh_type != SHT_PROGBITS || !(sh.sh_flags & SHF_EXECINSTR)) continue;
        Elf_Data *data = elf_getdata(scn, nullptr);
        if (!data || !data->d_buf) continue;
        const auto *bytes = static_cast<const uint8_t *>(data->d_buf);
        auto &marks = mapping[elf_ndxscn(scn)];
        std::sort(marks.begin(), marks.end());
        // Without mapping symbols the whole section is taken as Thumb code.
        if (marks.empty() || marks.front().first > sh.sh_addr) marks.insert(marks.begin(), {sh.sh_addr, true});
        for (size_t m = 0; m < marks.size(); ++m) {
            if (!marks[m].second) continue;
            const uint64_t from = marks[m].first, to = m + 1 < marks.size() ? marks[m + 1].first : sh.sh_addr + data->d_size;
            for (uint64_t a = from; a + 2 <= to && a + 2 <= sh.sh_addr + data->d_size;) {
                const size_t off = a - sh.sh_addr;
                const uint16_t hw = static_cast<uint16_t>(bytes[off] | (bytes[off + 1] << 8));
                const unsigned size = starts_32bit(hw) ? 4 : 2;
                code.insns.push_back({flash_address(a), size, size == 2 && is_cond_branch(hw)});
                a += size;
            }
        }
    }
    std::sort(code.insns.begin(), code.insns.end(), [](const Insn &x, const Insn &y) { return x.addr < y.addr; });
}

void read_lines(Dwarf *dw, ImageCode &code) {
    std::map<std::string, unsigned> file_index;
    std::map<std::string, bool> readable;
    Dwarf_CU *cu = nullptr;
    Dwarf_Die cudie;
    Dwarf_Half version = 0;
    uint8_t unit_type = 0;
    while (dwarf_get_units(dw, cu, &cu, &version, &unit_type, &cudie, nullptr) == 0) {
        Dwarf_Lines *lines = nullptr;
        size_t n = 0;
        if (dwarf_getsrclines(&cudie, &lines, &n) != 0) continue;
        for (size_t i = 0; i + 1 < n; ++i) {
            Dwarf_Line *l = dwarf_onesrcline(lines, i), *next = dwarf_onesrcline(lines, i + 1);
            bool end = false;
            Dwarf_Addr a = 0, b = 0;
            int line = 0;
            if (!l || !next || dwarf_lineendsequence(l, &end) != 0 || end) continue;
            if (dwarf_lineaddr(l, &a) != 0 || dwarf_lineaddr(next, &b) != 0 || b <= a) continue;
            if (dwarf_lineno(l, &line) != 0 || line <= 0) continue;  // line 0: code of no source line
            const char *src = dwarf_linesrc(l, nullptr, nullptr);
            if (!src) continue;
            const std::string path = fs::path(src).lexically_normal().string();
            // A source this machine does not hold (a relative path of a library built elsewhere:
            // newlib, libgcc) is left out: no report can show it.
            const auto kept = readable.find(path);
            const bool keep = kept != readable.end() ? kept->second : (readable[path] = fs::path(path).is_absolute() && fs::is_regular_file(path));
            if (!keep) continue;
            auto [it, added] = file_index.emplace(path, static_cast<unsigned>(code.file_names.size()));
            if (added) code.file_names.push_back(path);
            code.ranges.push_back({flash_address(a), flash_address(b), it->second, static_cast<unsigned>(line)});
        }
    }
    std::sort(code.ranges.begin(), code.ranges.end(), [](const LineRange &x, const LineRange &y) { return x.start < y.start; });
}

// Where each function with code is declared (DW_TAG_subprogram with DW_AT_low_pc): the line
// lcov's FN names, which the entry instruction's line is not when an inlined header comes first.
void read_declarations(Dwarf *dw, ImageCode &code) {
    Dwarf_CU *cu = nullptr;
    Dwarf_Die cudie;
    Dwarf_Half version = 0;
    uint8_t unit_type = 0;
    while (dwarf_get_units(dw, cu, &cu, &version, &unit_type, &cudie, nullptr) == 0) {
        dwarf_getfuncs(
            &cudie,
            [](Dwarf_Die *fn, void *arg) {
                auto &declared = *static_cast<std::map<uint64_t, std::pair<std::string, unsigned>> *>(arg);
                Dwarf_Addr low = 0;
                int line = 0;
                const char *file = dwarf_decl_file(fn);
                if (dwarf_lowpc(fn, &low) == 0 && file && dwarf_decl_line(fn, &line) == 0 && line > 0)
                    declared.emplace(flash_address(low), std::make_pair(fs::path(file).lexically_normal().string(), static_cast<unsigned>(line)));
                return static_cast<int>(DWARF_CB_OK);
            },
            &code.declared, 0);
    }
}

ImageCode read_image(const std::string &path) {
    ImageCode code;
    ElfFile f;
    if (elf_version(EV_CURRENT) == EV_NONE) throw InputError("libelf: " + std::string(elf_errmsg(-1)));
    f.fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (f.fd < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    f.elf = elf_begin(f.fd, ELF_C_READ, nullptr);
    if (!f.elf || elf_kind(f.elf) != ELF_K_ELF)
        throw InputError(path + ": coverage needs the ELF image (its symbols and DWARF), not a raw binary or HEX");
    std::map<size_t, std::vector<std::pair<uint64_t, bool>>> mapping;
    read_symbols(f.elf, code, mapping);
    decode_code(f.elf, code, mapping);
    f.dwarf = dwarf_begin_elf(f.elf, DWARF_C_READ, nullptr);
    if (!f.dwarf) throw InputError(path + ": no DWARF debug information (build the image with -g): " + dwarf_errmsg(-1));
    read_lines(f.dwarf, code);
    read_declarations(f.dwarf, code);
    if (code.ranges.empty()) throw InputError(path + ": its DWARF has no line table (build the image with -g)");
    return code;
}

// The demangled symbol, and the same without its parameter list and clone suffix.
std::pair<std::string, std::string> demangled(const std::string &symbol) {
    int status = 0;
    std::unique_ptr<char, void (*)(void *)> d(abi::__cxa_demangle(symbol.c_str(), nullptr, nullptr, &status), std::free);
    std::string pretty = status == 0 && d ? std::string(d.get()) : symbol;
    std::string bare = pretty;
    int depth = 0;
    for (size_t i = 0; i < bare.size(); ++i) {
        static const std::string anonymous = "(anonymous namespace)";
        if (bare.compare(i, anonymous.size(), anonymous) == 0) {
            i += anonymous.size() - 1;
            continue;
        }
        if (bare[i] == '<') ++depth;
        else if (bare[i] == '>') --depth;
        else if (bare[i] == '(' && depth == 0 && i > 0 && bare.compare(0, i, "operator") != 0 &&
                 !(i >= 8 && bare.compare(i - 8, 8, "operator") == 0)) {
            bare.resize(i);
            break;
        }
    }
    if (const size_t dot = bare.find('.'); dot != std::string::npos && status != 0) bare.resize(dot);  // a C clone: f.constprop.0
    return {pretty, bare};
}

// The demangled name (without parameters) of the function holding `a`; "[0x...]" if none.
std::string function_name_at(const ImageCode &code, uint64_t a) {
    auto it = std::upper_bound(code.functions.begin(), code.functions.end(), a, [](uint64_t x, const ElfSymbol &f) { return x < f.addr; });
    if (it != code.functions.begin() && a < std::prev(it)->addr + std::prev(it)->size) return demangled(std::prev(it)->name).second;
    char b[24];
    std::snprintf(b, sizeof b, "[0x%08llx]", static_cast<unsigned long long>(a));
    return b;
}

// The plugin's call-path tree as paths of function names: a node's frames are its ancestors'
// entries and its own; a TB in another function than its node's entry (a tail call by B, code
// reached by a computed jump) adds that function as one more frame. Instructions per path
// from the TBs' decoded lengths; a node's deepest stack from its lowest store.
void map_call_paths(const ImageCode &code, const RawCoverage &raw, Coverage &cov) {
    std::vector<std::vector<std::string>> frames(raw.nodes.size());
    std::map<std::vector<std::string>, CallPath> paths;
    for (const auto &d : raw.nodes) {
        if (d.id != d.parent) frames[d.id] = frames[d.parent];
        frames[d.id].push_back(function_name_at(code, flash_address(d.entry)));
        if (d.lowest != UINT64_MAX && code.stack_top && d.lowest >= code.ram_start && d.lowest < code.stack_top) {
            CallPath &p = paths[frames[d.id]];
            p.stack_bytes = std::max(p.stack_bytes, static_cast<int64_t>(code.stack_top - d.lowest));
        }
    }
    for (const auto &c : raw.path_counts) {
        const uint64_t start = flash_address(c.start), end = flash_address(c.end);
        auto it = std::lower_bound(code.insns.begin(), code.insns.end(), start, [](const Insn &i, uint64_t x) { return i.addr < x; });
        uint64_t n = 0;
        for (; it != code.insns.end() && it->addr < end; ++it) ++n;
        if (n == 0) n = std::max<uint64_t>(1, (end - start) / 2);  // as map_coverage counts code outside the ELF
        std::vector<std::string> f = frames[c.node];
        const std::string here = function_name_at(code, start);
        if (f.back() != here) f.push_back(here);
        CallPath &p = paths[f];
        p.instructions += c.execs * n;
        p.worst_instructions += c.worst * n;
    }
    for (auto &[f, p] : paths) {
        p.frames = f;
        cov.call_paths.push_back(std::move(p));
    }
    cov.unmatched_returns = raw.unmatched_returns;
}

}  // namespace

Coverage map_coverage(const std::string &elf_path, const RawCoverage &raw, const std::string &focus_name) {
    const ImageCode code = read_image(elf_path);
    Coverage cov;
    cov.image = elf_path;
    cov.stack_top = code.stack_top;
    cov.stack_bottom = code.stack_bottom;
    const auto insn_at = [&](uint64_t a) {
        return std::lower_bound(code.insns.begin(), code.insns.end(), a, [](const Insn &i, uint64_t x) { return i.addr < x; });
    };
    std::vector<uint64_t> count(code.insns.size(), 0);
    for (const auto &tb : raw.tbs) {
        const uint64_t start = flash_address(tb.start), end = flash_address(tb.end);
        uint64_t n = 0;
        for (auto it = insn_at(start); it != code.insns.end() && it->addr < end; ++it, ++n) count[it - code.insns.begin()] += tb.execs;
        if (n == 0) {  // code the ELF does not hold (RAM, a boot loader): two bytes an instruction, at least one
            n = std::max<uint64_t>(1, (end - start) / 2);
            cov.outside_image += tb.execs * n;
        }
        cov.instructions += tb.execs * n;
    }
    std::map<uint64_t, std::pair<uint64_t, uint64_t>> outcome;
    for (const auto &b : raw.branches) {
        auto &o = outcome[flash_address(b.addr)];
        o.first += b.taken;
        o.second += b.not_taken;
        cov.unresolved_branches += b.unresolved;
    }
    const auto line_of = [&](uint64_t a) -> const LineRange * {
        auto it = std::upper_bound(code.ranges.begin(), code.ranges.end(), a, [](uint64_t x, const LineRange &r) { return x < r.start; });
        if (it == code.ranges.begin()) return nullptr;
        --it;
        return a < it->end ? &*it : nullptr;
    };
    // Lines: the most any of their instructions executed; branches: in address order per line.
    std::map<std::pair<unsigned, unsigned>, uint64_t> line_count;
    std::map<std::pair<unsigned, unsigned>, unsigned> blocks;
    std::vector<const LineRange *> insn_line(code.insns.size(), nullptr);
    std::vector<CovBranch> branch_of(code.insns.size());
    for (size_t i = 0; i < code.insns.size(); ++i) {
        const LineRange *r = line_of(code.insns[i].addr);
        insn_line[i] = r;
        if (!r) continue;
        uint64_t &lc = line_count[{r->file, r->line}];
        lc = std::max(lc, count[i]);
        if (!code.insns[i].cond_branch) continue;
        CovBranch b;
        b.file = code.file_names[r->file];
        b.line = r->line;
        b.block = blocks[{r->file, r->line}]++;
        b.addr = code.insns[i].addr;
        if (count[i] > 0) {
            const auto o = outcome.find(b.addr);
            b.taken = o == outcome.end() ? 0 : static_cast<int64_t>(o->second.first);
            b.not_taken = o == outcome.end() ? 0 : static_cast<int64_t>(o->second.second);
        }
        branch_of[i] = b;
        cov.file_branches[b.file].push_back(b);
    }
    for (const auto &[key, n] : line_count) cov.files[code.file_names[key.first]].push_back({code.file_names[key.first], key.second, n});
    // Stack: the lowest address each SP-relative store wrote below the stack's top.
    std::map<uint64_t, uint64_t> lowest_by_insn;
    for (const auto &s : raw.stores)
        if (code.stack_top && s.lowest >= code.ram_start && s.lowest < code.stack_top) lowest_by_insn[flash_address(s.insn)] = s.lowest;
    for (const auto &fn : code.functions) {
        auto first = insn_at(fn.addr);
        if (first == code.insns.end() || first->addr != fn.addr) continue;  // not code the decoder walked
        const LineRange *entry = insn_line[first - code.insns.begin()];
        CovFunction f;
        f.symbol = fn.name;
        std::tie(f.pretty, f.name) = demangled(fn.name);
        if (entry) {  // else no source line: a library without debug information, in the profile only
            f.file = code.file_names[entry->file];
            f.line = entry->line;
            // Its declaration, if that file has code (lcov puts FN in an SF record of lines).
            if (const auto d = code.declared.find(fn.addr); d != code.declared.end() &&
                std::find(code.file_names.begin(), code.file_names.end(), d->second.first) != code.file_names.end())
                std::tie(f.file, f.line) = d->second;
        }
        f.addr = fn.addr;
        f.size = fn.size;
        f.entries = count[first - code.insns.begin()];
        std::map<std::pair<unsigned, unsigned>, uint64_t> lines;
        for (auto it = first; it != code.insns.end() && it->addr < fn.addr + fn.size; ++it) {
            const size_t i = it - code.insns.begin();
            f.instructions += count[i];
            if (const LineRange *r = insn_line[i]) {
                uint64_t &lc = lines[{r->file, r->line}];
                lc = std::max(lc, count[i]);
                if (it->cond_branch) f.branches.push_back(branch_of[i]);
            }
            if (const auto s = lowest_by_insn.find(it->addr); s != lowest_by_insn.end()) {
                const int64_t depth = static_cast<int64_t>(code.stack_top - s->second);
                f.stack_bytes = std::max(f.stack_bytes, depth);
                if (depth > cov.stack_deepest_bytes) {
                    cov.stack_deepest_bytes = depth;
                    cov.stack_deepest_in = f.name;
                }
            }
        }
        for (const auto &[key, n] : lines) f.lines.push_back({code.file_names[key.first], key.second, n});
        cov.functions.push_back(std::move(f));
    }
    map_call_paths(code, raw, cov);
    if (raw.focus) cov.focus = focus_name.empty() ? function_name_at(code, flash_address(raw.focus)) : focus_name;
    cov.focus_activations = raw.focus_activations;
    cov.focus_abandoned = raw.focus_abandoned;
    cov.focus_worst_instructions = raw.focus_worst_instructions;
    return cov;
}

// Vector i of the table at the start of flash (RM0091 11.1.3; ARMv6-M ARM B1.5.3: word 0 the
// initial SP, 1 reset, 2-15 the system exceptions, 16-47 the STM32F072's 32 IRQs) if it is a
// Thumb address in the image; 0 if not.
static uint64_t vector_entry(const std::vector<uint8_t> &flash, size_t i) {
    if (4 * i + 4 > flash.size()) return 0;
    const uint64_t w = static_cast<uint64_t>(flash[4 * i]) | static_cast<uint64_t>(flash[4 * i + 1]) << 8 |
                       static_cast<uint64_t>(flash[4 * i + 2]) << 16 | static_cast<uint64_t>(flash[4 * i + 3]) << 24;
    const uint64_t a = flash_address(w & ~1ull);
    return (w & 1u) && a >= kFlashBase && a < kFlashBase + flash.size() ? a : 0;
}

std::vector<uint64_t> exception_entries(const std::vector<uint8_t> &flash) {
    constexpr size_t kVectors = 48;
    std::set<uint64_t> entries;
    for (size_t i = 2; i < kVectors; ++i)
        if (const uint64_t a = vector_entry(flash, i)) entries.insert(a);
    return {entries.begin(), entries.end()};
}

uint64_t reset_entry(const std::vector<uint8_t> &flash) { return vector_entry(flash, 1); }

std::vector<uint64_t> switch_helpers(const std::string &elf_path) {
    std::vector<uint64_t> out;
    for (const auto &fn : read_image(elf_path).functions)
        if (fn.name.rfind("__gnu_thumb1_case_", 0) == 0) out.push_back(fn.addr);
    return out;
}

uint64_t function_entry(const std::string &elf_path, const std::string &name) {
    // Exactly as named, or else the one function whose name ends in ::NAME (a function in an
    // anonymous namespace or a class: run_period for (anonymous namespace)::run_period).
    const ImageCode code = read_image(elf_path);
    std::string known;
    std::vector<std::pair<std::string, uint64_t>> by_suffix;
    for (const auto &fn : code.functions) {
        const auto [pretty, bare] = demangled(fn.name);
        if (fn.name == name || bare == name || pretty == name) return fn.addr;
        if (bare.size() > name.size() + 2 && bare.compare(bare.size() - name.size() - 2, std::string::npos, "::" + name) == 0)
            by_suffix.push_back({bare, fn.addr});
        if (known.size() < 400) known += (known.empty() ? "" : ", ") + bare;
    }
    if (by_suffix.size() == 1) return by_suffix.front().second;
    if (by_suffix.size() > 1) {
        std::string which;
        for (const auto &[n, a] : by_suffix) which += (which.empty() ? "" : ", ") + n;
        throw InputError(elf_path + ": '" + name + "' names " + std::to_string(by_suffix.size()) + " functions: " + which + " (give the whole name)");
    }
    throw InputError(elf_path + ": no function named '" + name.substr(0, 80) + (name.size() > 80 ? "...'" : "'") + " (its functions: " + known + (known.size() >= 400 ? ", ..." : "") + ")");
}

}  // namespace hil
