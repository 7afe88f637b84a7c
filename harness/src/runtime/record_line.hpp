// SPDX-License-Identifier: MIT
// One line of a recording (trace.csv, events.tsv, uartN_tx.tsv), formatted with
// std::to_chars: printf's cost dominated recording.
#pragma once
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>

#include "../capped_file.hpp"

namespace hil {

class RecordLine {
public:
    RecordLine &num(double v, int precision, std::chars_format f = std::chars_format::general) {
        p_ = std::to_chars(p_, end(), v, f, precision).ptr;
        return *this;
    }
    RecordLine &fixed(double v, int decimals) { return num(v, decimals, std::chars_format::fixed); }
    RecordLine &u(uint64_t v) {
        p_ = std::to_chars(p_, end(), v).ptr;
        return *this;
    }
    RecordLine &i(int64_t v) {
        p_ = std::to_chars(p_, end(), v).ptr;
        return *this;
    }
    RecordLine &hex2(uint8_t v) {
        static const char digits[] = "0123456789ABCDEF";
        return ch(digits[v >> 4]).ch(digits[v & 15]);
    }
    RecordLine &ch(char c) {
        if (p_ < end()) *p_++ = c;
        return *this;
    }
    RecordLine &str(const char *t, size_t n) {
        n = std::min<size_t>(n, static_cast<size_t>(end() - p_));
        std::memcpy(p_, t, n);
        p_ += n;
        return *this;
    }
    // The line so far, without its newline.
    const char *data() const { return buf_; }
    size_t size() const { return static_cast<size_t>(p_ - buf_); }
    void write(CappedFile &f) {
        ch('\n');
        f.write(buf_, size());
    }

private:
    static constexpr size_t kBytes = 1024;  // a trace row is about 200
    char *end() { return buf_ + kBytes - 1; }  // one byte kept for the newline
    char buf_[kBytes];
    char *p_ = buf_;
};

}  // namespace hil
