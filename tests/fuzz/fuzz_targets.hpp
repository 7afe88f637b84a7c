// SPDX-License-Identifier: MIT
// The fuzz targets: the image loader (ELF, Intel HEX, bin), the case parser, the bundle
// reader (status.json and the recordings hil evaluate reads) and merge's shard reader
// (a suite.json and a bundle's verdict.json). Any
// input must end in a result or an InputError naming what is wrong; anything else (a
// crash, another exception, a hang) is a bug. Built for libFuzzer with clang
// (tests/fuzz/run.sh) and, with replay_main.cpp, for the corpus test in ctest.
#pragma once
#include <cstddef>
#include <cstdint>

int fuzz_image(const uint8_t *data, size_t size);
int fuzz_case(const uint8_t *data, size_t size);
int fuzz_bundle(const uint8_t *data, size_t size);  // "status\n----\ntrace\n----\nevents\n----\nuart"
int fuzz_merge(const uint8_t *data, size_t size);   // "suite.json\n----\nverdict.json"
