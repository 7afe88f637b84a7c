// SPDX-License-Identifier: MIT
// A bundle file the run records into, with a cap: past its own limit, or once the
// bundle's shared budget is spent, lines are counted instead of written, and the file
// ends with one line saying what was dropped. A misbehaving firmware (a register polled
// in a loop, an interrupt storm) cannot fill the disk.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace hil {

// What all the files of one bundle may still take together, in bytes.
struct RecordBudget {
    uint64_t left;
};

class CappedFile {
public:
    CappedFile() = default;
    CappedFile(const CappedFile &) = delete;
    CappedFile &operator=(const CappedFile &) = delete;
    ~CappedFile() { close(); }

    // Throws std::runtime_error if the file cannot be written.
    void open(const std::string &path, uint64_t max_bytes, RecordBudget &budget);
    explicit operator bool() const { return f_ != nullptr; }

    // One whole line (or, for console.txt, one character): written only if it fits.
    void write(const char *data, size_t n);
    void put(char c) { write(&c, 1); }

    bool capped() const { return dropped_ > 0; }
    const std::string &name() const { return name_; }
    // Ends the file with the note "hilbench: capped ..." if anything was dropped.
    void close();

private:
    std::FILE *f_ = nullptr;
    std::string name_;
    uint64_t max_ = 0, written_ = 0, dropped_ = 0, dropped_bytes_ = 0;
    RecordBudget *budget_ = nullptr;
};

}  // namespace hil
