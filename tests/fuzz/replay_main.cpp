// SPDX-License-Identifier: MIT
// Corpus replay for ctest (no clang needed): every seed, and deterministic mutants of
// each (truncations, bit flips, byte insertions), through both fuzz targets.
//   fuzz_replay image|case|bundle|merge DIR...
#include <cstdio>
#include <cstring>
#include <string>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_targets.hpp"

int main(int argc, char **argv) {
    const std::string which = argc >= 2 ? argv[1] : "";
    const auto target = which == "image" ? fuzz_image : which == "case" ? fuzz_case : which == "bundle" ? fuzz_bundle
                        : which == "merge" ? fuzz_merge : nullptr;
    if (argc < 3 || !target) {
        std::fprintf(stderr, "usage: fuzz_replay image|case|bundle|merge CORPUS_DIR...\n");
        return 64;
    }
    size_t inputs = 0;
    uint32_t rng = 12345;  // deterministic mutants
    const auto next = [&] { return rng = rng * 1664525u + 1013904223u; };
    for (int a = 2; a < argc; ++a) {
        for (const auto &e : std::filesystem::directory_iterator(argv[a])) {
            std::ifstream in(e.path(), std::ios::binary);
            const std::vector<uint8_t> seed((std::istreambuf_iterator<char>(in)), {});
            target(seed.data(), seed.size());
            ++inputs;
            for (int m = 0; m < 200; ++m) {
                std::vector<uint8_t> v = seed;
                switch (m % 4) {
                case 0: v.resize(v.empty() ? 0 : next() % v.size()); break;  // truncated
                case 1: if (!v.empty()) v[next() % v.size()] ^= static_cast<uint8_t>(1u << (next() % 8)); break;
                case 2: if (!v.empty()) v[next() % v.size()] = static_cast<uint8_t>(next()); break;
                case 3: v.insert(v.begin() + (v.empty() ? 0 : next() % v.size()), static_cast<uint8_t>(next())); break;
                }
                target(v.data(), v.size());
                ++inputs;
            }
        }
    }
    std::printf("ok: %zu %s inputs (seeds and mutants), no crash and no unexpected exception\n", inputs, argv[1]);
    return 0;
}
