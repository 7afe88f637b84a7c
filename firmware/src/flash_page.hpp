// SPDX-License-Identifier: MIT
// Writing one 2 KiB page of main flash: unlock, page erase, half-word programming,
// read-back, lock (RM0091 §3.2.2). Every BSY wait is bounded.
#pragma once
#include <stdint.h>

#include "params.hpp"

namespace flash_page {

constexpr uint32_t kPageBytes = 2048;  // RM0091 §3.2.1: 64 pages of 2 KiB
// The parameter page: the last page of the STM32F072RB's 128 KiB (the linker keeps it free).
constexpr uintptr_t kParamPage = hlink::kParamPageAddress;

enum class Result : uint8_t { Ok, EraseFailed, ProgramFailed, VerifyFailed };

// Erases the page at `page` and programs n bytes (n even, n <= kPageBytes) from `data`.
// Takes up to ~45 ms (page erase 20..40 ms, datasheet table 39): the caller keeps the
// motors safe and refreshes the watchdog before and after.
Result write(uintptr_t page, const uint8_t *data, unsigned n);

inline const uint8_t *read(uintptr_t page) { return reinterpret_cast<const uint8_t *>(page); }

}  // namespace flash_page
