// SPDX-License-Identifier: MIT
// Crash record kept across a reset in .noinit RAM: written by the fault handler,
// reported once in the next Boot frame.
#pragma once
#include <stdint.h>

namespace fault_record {

struct Record {
    uint32_t magic;        // kFresh or kReported when the rest is valid
    uint32_t count;        // fault resets since the record was last invalid
    uint32_t exception;    // IPSR exception number (3 = HardFault)
    uint32_t pc;           // stacked PC of the faulting code (0 if the stack was unusable)
    uint32_t lr;           // stacked LR
    uint32_t xpsr;         // stacked xPSR
    uint32_t exc_return;   // EXC_RETURN in LR on handler entry
    uint32_t streak;       // fault resets in a row: cleared once a boot has run kSteadyPeriods
    uint32_t check;        // ~magic
};

constexpr uint32_t kFresh = 0xFA017ED1u;
constexpr uint32_t kReported = 0xFA017ED2u;

// The record itself (section .noinit, not touched by the start-up code).
extern Record g_record;

// The record holds a fault (reported or not) and has not been lost with SRAM.
bool valid();
// True once after a fault reset: marks the record reported and leaves it readable.
bool take_unreported();

// Control periods (1 s) a boot must run before its fault resets no longer count as in a row.
constexpr uint32_t kSteadyPeriods = 200;
// Fault resets in a row so far (0 if the record is not valid).
uint32_t streak();
// This boot has run kSteadyPeriods: the next fault starts a new streak.
void clear_streak();

}  // namespace fault_record
