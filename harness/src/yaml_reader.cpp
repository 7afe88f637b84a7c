// SPDX-License-Identifier: MIT
// Fail-closed YAML reading shared by every input file (yaml_reader.hpp).
#include "yaml_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

namespace hil {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxYamlDepth = 32;

// What YAML allows but a case must not have: a key that is not a plain scalar (a list or a
// mapping as a key), and a key given twice in one mapping (yaml-cpp keeps both and a
// lookup finds only the first, so a second `criteria:` would be dropped in silence).
constexpr size_t kMaxYamlNodes = 1u << 18;  // aliases can expand a small file into a vast tree

void check_structure(const Reader &r, const YAML::Node &n, int depth, size_t &nodes) {
    if (depth > kMaxYamlDepth) r.fail(n, "nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    if (++nodes > kMaxYamlNodes) r.fail(n, "more than " + std::to_string(kMaxYamlNodes) + " values (aliases expanding?)");
    if (n.IsSequence())
        for (const auto &x : n) check_structure(r, x, depth + 1, nodes);
    if (!n.IsMap()) return;
    std::map<std::string, int> seen;  // key -> its line
    for (const auto &kv : n) {
        if (!kv.first.IsScalar()) r.fail(kv.first, "a key must be a plain word, not a list, a mapping or null");
        const std::string &k = kv.first.Scalar();
        const int line = kv.first.Mark().line + 1;
        if (const auto it = seen.find(k); it != seen.end())
            r.fail(kv.first, "key " + r.quoted(k) + " given twice in one mapping (first on line " + std::to_string(it->second) + ")");
        seen.emplace(k, line);
        check_structure(r, kv.second, depth + 1, nodes);
    }
}

}  // namespace

YAML::Node load_yaml(const Reader &r, const std::string &text) {
    if (text.size() > (1u << 20)) throw InputError(r.file() + ": larger than 1 MiB; not a case file");
    YAML::Node root;
    try {
        root = YAML::Load(text);
    } catch (const YAML::Exception &e) {
        std::ostringstream os;
        os << r.file() << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg;
        throw InputError(os.str());
    }
    size_t nodes = 0;
    check_structure(r, root, 0, nodes);
    return root;
}

namespace {

// The folder a case's file references must stay in: the Git work tree holding the case
// file, or the case's folder if it is in none.
fs::path case_tree(const std::string &case_path) {
    std::error_code ec;
    fs::path dir = fs::weakly_canonical(fs::absolute(case_path).parent_path(), ec);
    for (fs::path p = dir; !p.empty(); p = p.parent_path()) {
        if (fs::exists(p / ".git", ec)) return p;
        if (p == p.parent_path()) break;
    }
    return dir;
}

bool inside(const fs::path &file, const fs::path &dir) {
    const auto [d, f] = std::mismatch(dir.begin(), dir.end(), file.begin(), file.end());
    return d == dir.end();
}

}  // namespace

std::string file_ref(const Reader &r, const YAML::Node &n, const std::string &key, const std::string &case_path,
                     uintmax_t max_bytes, bool allow_outside) {
    fs::path p = r.text(n, key);
    if (p.empty()) r.fail(n, "'" + key + "' is empty");
    if (p.is_relative()) p = fs::path(case_path).parent_path() / p;
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(fs::absolute(p), ec);
    if (ec || !fs::exists(real, ec)) r.fail(n, "'" + key + "': no such file " + p.lexically_normal().string());
    if (!fs::is_regular_file(real, ec)) r.fail(n, "'" + key + "': " + real.string() + " is not a regular file");
    if (fs::file_size(real, ec) > max_bytes)
        r.fail(n, "'" + key + "': " + real.string() + " is larger than " + std::to_string(max_bytes >> 20) + " MiB");
    const fs::path tree = case_tree(case_path);
    if (!allow_outside && !inside(real, tree))
        r.fail(n, "'" + key + "': " + real.string() + " lies outside the case's tree " + tree.string() +
                      " (a case may name only files beside it; hil run --allow-outside-paths lifts this for a trusted case)");
    return real.string();
}

std::string read_small_file(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::string text;
    char buf[65536];
    while (in && text.size() <= (1u << 20)) {
        in.read(buf, sizeof buf);
        text.append(buf, static_cast<size_t>(in.gcount()));
    }
    return text;
}

}  // namespace hil
