// SPDX-License-Identifier: MIT
#include "capped_file.hpp"

#include <cinttypes>
#include <filesystem>
#include <stdexcept>

namespace hil {

void CappedFile::open(const std::string &path, uint64_t max_bytes, RecordBudget &budget) {
    close();
    // Fully buffered by stdio in 4 KiB writes (glibc ignores a setvbuf size without a buffer
    // of the caller's; 1 MiB buffers measured no faster).
    f_ = std::fopen(path.c_str(), "w");
    if (!f_) throw std::runtime_error("cannot write " + path);
    name_ = std::filesystem::path(path).filename().string();
    max_ = max_bytes;
    written_ = dropped_ = dropped_bytes_ = 0;
    budget_ = &budget;
}

void CappedFile::write(const char *data, size_t n) {
    if (!f_) return;
    if (dropped_ || written_ + n > max_ || n > budget_->left) {
        ++dropped_;
        dropped_bytes_ += n;
        return;
    }
    std::fwrite(data, 1, n, f_);
    written_ += n;
    budget_->left -= n;
}

void CappedFile::close() {
    if (!f_) return;
    if (dropped_)
        std::fprintf(f_, "\nhilbench: %s capped at %" PRIu64 " bytes (max_file_mb / max_bundle_mb): %" PRIu64
                         " more writes (%" PRIu64 " bytes) dropped\n",
                     name_.c_str(), written_, dropped_, dropped_bytes_);
    std::fclose(f_);
    f_ = nullptr;
}

}  // namespace hil
