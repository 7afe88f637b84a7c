// SPDX-License-Identifier: MIT
// Reading the bench's YAML inputs (cases, boards, rig presets, parameter files) fail-closed:
// errors name file, line and key; duplicate keys, non-scalar keys, deep nesting and alias
// bombs are refused; files a case names stay inside the case's tree.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil {

// A user error in an input file: "file:line: message".
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Reader {
public:
    // echo: whether errors may quote the file's text. Off for a file the case only names
    // (params_file): an error must not print the content of a file that is not a case.
    explicit Reader(std::string file, bool echo = true) : file_(std::move(file)), echo_(echo) {}

    // A value from the file as an error quotes it: 'text', or nothing where it must not be shown.
    std::string quoted(const std::string &text) const { return echo_ ? "'" + text + "'" : "(value not shown)"; }

    [[noreturn]] void fail(const YAML::Node &n, const std::string &msg) const {
        std::ostringstream os;
        os << file_ << ":" << (n.Mark().line >= 0 ? n.Mark().line + 1 : 0) << ": " << msg;
        throw InputError(os.str());
    }

    void only(const YAML::Node &map, const std::string &where, std::initializer_list<const char *> keys) const {
        only(map, where, std::vector<std::string>(keys.begin(), keys.end()));
    }
    void only(const YAML::Node &map, const std::string &where, const std::vector<std::string> &keys) const {
        if (!map.IsMap()) fail(map, where + " must be a mapping");
        std::set<std::string> allowed(keys.begin(), keys.end());
        for (const auto &kv : map) {
            const std::string k = kv.first.Scalar();
            if (!allowed.count(k)) {
                std::string list;
                for (const auto &a : allowed) list += (list.empty() ? "" : ", ") + a;
                fail(kv.first, "unknown key '" + k + "' in " + where + " (allowed: " + list + ")");
            }
        }
    }

    // only() with the keys a schema table names (each row's `key`): the table the loader reads
    // is the list of what a mapping may hold.
    template <class Spec>
    void only_keys(const YAML::Node &map, const std::string &where, const std::vector<Spec> &specs) const {
        std::vector<std::string> keys;
        for (const auto &s : specs) keys.push_back(s.key);
        only(map, where, keys);
    }

    double number(const YAML::Node &n, const std::string &key, double min, double max) const {
        if (!n.IsScalar()) fail(n, "'" + key + "' must be a number");
        double v;
        try {
            v = n.as<double>();
        } catch (const YAML::Exception &) {
            fail(n, "'" + key + "' must be a number, got " + quoted(n.Scalar()));
        }
        if (!std::isfinite(v) || v < min || v > max) {
            std::ostringstream os;
            os.precision(12);  // whole bounds as written (4294967295, not 4.29497e+09)
            os << "'" << key << "' = " << (echo_ ? n.Scalar() : std::string("(value not shown)")) << " is out of range ["
               << min << ", " << max << "]";
            fail(n, os.str());
        }
        return v;
    }

    double number(const YAML::Node &map, const char *key, double min, double max, double dflt) const {
        const YAML::Node n = map[key];
        return n ? number(n, key, min, max) : dflt;
    }

    std::string text(const YAML::Node &n, const std::string &key, size_t max_len = 4096) const {
        if (!n.IsScalar()) fail(n, "'" + key + "' must be a string");
        if (n.Scalar().size() > max_len) fail(n, "'" + key + "' is longer than " + std::to_string(max_len) + " characters");
        return n.Scalar();
    }

    bool boolean(const YAML::Node &n, const std::string &key) const {
        try {
            return n.as<bool>();
        } catch (const YAML::Exception &) {
            fail(n, "'" + key + "' must be true or false");
        }
    }

    const std::string &file() const { return file_; }

private:
    std::string file_;
    bool echo_;
};

// The file's text parsed, after checking its structure (depth, size, keys); throws InputError.
YAML::Node load_yaml(const Reader &r, const std::string &text);
// A file read whole, up to a little over 1 MiB (the callers refuse larger ones).
std::string read_small_file(const std::string &path);
// A file an input names (image, params_file, board, rig): relative to the naming file, a
// regular file (not a device, a FIFO or a folder) of at most max_bytes, inside the naming
// file's tree (its Git work tree, or its folder if in none) unless allow_outside.
std::string file_ref(const Reader &r, const YAML::Node &n, const std::string &key, const std::string &naming_file,
                     uintmax_t max_bytes, bool allow_outside);

}  // namespace hil
