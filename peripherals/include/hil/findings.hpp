// SPDX-License-Identifier: MIT
// The models' reports of the bench's gaps and the firmware's mistakes, counted per
// (kind, block, register offset, guest PC): a firmware that polls an unmodelled register
// a million times is one key with a count, its first few reports logged whole.
#pragma once
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hil/periph.hpp"

namespace hil {

// QEMU's two log classes: what the bench lacks (LOG_UNIMP), what the firmware did wrong (LOG_GUEST_ERROR).
enum class Finding : uint8_t { unmodelled, guest_error };
inline const char *finding_name(Finding k) { return k == Finding::unmodelled ? "unmodelled" : "guest_error"; }

class FindingCounter {
public:
    static constexpr uint64_t kLoggedPerKey = 5;  // reports of one key logged whole; the rest only counted
    static constexpr size_t kMaxKeys = 4096;      // distinct keys kept; past it, one overflow row per kind
    static constexpr const char *kOverflowBlock = "(other keys)";

    struct Key {
        Finding kind;
        const char *block;  // a name that lives as long as the chip (a string literal or a block's own)
        uint32_t reg;       // offset in the block; 0 for a report that stands for the whole block
        uint32_t pc;        // guest PC; 0 if unknown or for the whole block
        bool whole_block = false;  // GapScope::block: one key for every access to the block
        bool operator==(const Key &o) const {
            return kind == o.kind && block == o.block && reg == o.reg && pc == o.pc && whole_block == o.whole_block;
        }
    };
    struct Row {
        Key key;
        uint64_t count;
        Time first;
    };

    // Counts one report; returns how many of its key there are now (1 for the first). A
    // report is logged whole while that is at most kLoggedPerKey (a whole block's: only the
    // first); keys past kMaxKeys share the overflow row of their kind, which is never logged.
    uint64_t count(const Key &key, Time t) {
        ++totals_[static_cast<size_t>(key.kind)];
        auto it = rows_.find(key);
        if (it == rows_.end()) {
            if (rows_.size() >= kMaxKeys) {
                Row &o = overflow_[static_cast<size_t>(key.kind)];
                if (o.count++ == 0) o = {{key.kind, kOverflowBlock, 0, 0}, 1, t};
                return kLoggedPerKey + 1;
            }
            it = rows_.emplace(key, Row{key, 0, t}).first;
        }
        return ++it->second.count;
    }
    // Whether a further report of the key is only counted (logged kLoggedPerKey times, a whole
    // block's once), and n such reports counted at once (the fast-forward's skipped reads).
    bool only_counted(const Key &key) const {
        const auto it = rows_.find(key);
        return it != rows_.end() && it->second.count >= (key.whole_block ? 1 : kLoggedPerKey);
    }
    void count_more(const Key &key, uint64_t n) {
        const auto it = rows_.find(key);
        if (it == rows_.end()) return;
        totals_[static_cast<size_t>(key.kind)] += n;
        it->second.count += n;
    }
    uint64_t total(Finding kind) const { return totals_[static_cast<size_t>(kind)]; }
    size_t keys() const { return rows_.size(); }
    // The n most counted keys (ties: the first seen first), overflow rows included.
    std::vector<Row> top(size_t n) const {
        std::vector<Row> all;
        all.reserve(rows_.size() + 2);
        for (const auto &[k, r] : rows_) all.push_back(r);
        for (const Row &o : overflow_)
            if (o.count) all.push_back(o);
        std::sort(all.begin(), all.end(), [](const Row &a, const Row &b) {
            if (a.count != b.count) return a.count > b.count;
            if (a.first != b.first) return a.first < b.first;
            if (a.key.reg != b.key.reg) return a.key.reg < b.key.reg;
            return a.key.pc < b.key.pc;
        });
        if (all.size() > n) all.resize(n);
        return all;
    }

private:
    struct Hash {
        size_t operator()(const Key &k) const {
            uint64_t h = reinterpret_cast<uintptr_t>(k.block) * 0x9E3779B97F4A7C15ull;
            h ^= (uint64_t{k.reg} << 32 | k.pc) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
            return static_cast<size_t>(h ^ (static_cast<uint64_t>(k.kind) << 1 | k.whole_block));
        }
    };
    std::unordered_map<Key, Row, Hash> rows_;
    uint64_t totals_[2] = {0, 0};
    Row overflow_[2] = {};
};

}  // namespace hil
