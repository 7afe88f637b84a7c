// SPDX-License-Identifier: MIT
// Fuzz targets (fuzz_targets.hpp).
#include "fuzz_targets.hpp"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "case_file.hpp"
#include "evaluate.hpp"
#include "image.hpp"
#include "shards.hpp"

namespace {
// A scratch folder of this process's own for the targets that read files.
const std::string &scratch() {
    static const std::string dir = [] {
        char t[] = "/tmp/hil-fuzz-XXXXXX";
        const char *d = mkdtemp(t);
        return std::string(d ? d : "/tmp");
    }();
    return dir;
}

// The input cut at each "\n----\n" into up to `n` files' contents.
std::vector<std::string> parts(const uint8_t *data, size_t size, size_t n) {
    std::vector<std::string> out;
    std::string_view rest(reinterpret_cast<const char *>(data), size);
    while (out.size() + 1 < n) {
        const size_t at = rest.find("\n----\n");
        if (at == std::string_view::npos) break;
        out.emplace_back(rest.substr(0, at));
        rest.remove_prefix(at + 6);
    }
    out.emplace_back(rest);
    out.resize(n);
    return out;
}

void put(const std::string &path, const std::string &text) { std::ofstream(path, std::ios::binary) << text; }
}  // namespace

int fuzz_image(const uint8_t *data, size_t size) {
    try {
        const hil::FlashImage img = hil::parse_image(std::vector<uint8_t>(data, data + size), "fuzz-input");
        if (img.flash.size() > 128 * 1024) __builtin_trap();  // never more than the chip's flash
    } catch (const hil::InputError &) {
    }
    return 0;
}

int fuzz_case(const uint8_t *data, size_t size) {
    try {
        hil::parse_case(std::string(reinterpret_cast<const char *>(data), size), "fuzz-input.yaml", HIL_RIGS_DIR);
    } catch (const hil::InputError &) {
    }
    return 0;
}

int fuzz_bundle(const uint8_t *data, size_t size) {
    const std::string dir = scratch() + "/bundle";
    ::mkdir(dir.c_str(), 0755);
    const std::vector<std::string> p = parts(data, size, 4);
    put(dir + "/status.json", p[0]);
    put(dir + "/trace.csv", p[1]);
    put(dir + "/events.tsv", p[2]);
    put(dir + "/uart1_tx.tsv", p[3]);
    try {
        hil::Case c;
        hil::unjudgeable_bundle(dir, c);
        hil::read_trace(dir + "/trace.csv");
        hil::read_events(dir + "/events.tsv");
        hil::read_uart(dir + "/uart1_tx.tsv");
    } catch (const hil::InputError &) {
    }
    return 0;
}

int fuzz_merge(const uint8_t *data, size_t size) {
    // One shard folder's suite.json, and a bundle verdict its first case may point at.
    const std::string dir = scratch() + "/shard";
    ::mkdir(dir.c_str(), 0755);
    const std::vector<std::string> p = parts(data, size, 2);
    put(dir + "/suite.json", p[0]);
    ::mkdir((dir + "/a").c_str(), 0755);
    put(dir + "/a/verdict.json", p[1]);
    try {
        const std::vector<hil::Shard> shards = {hil::read_shard(dir)};
        hil::check_shards(shards);
    } catch (const hil::InputError &) {
    }
    return 0;
}

#ifdef HIL_LIBFUZZER
// One binary per target: -DHIL_FUZZ_TARGET=fuzz_image or fuzz_case.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return HIL_FUZZ_TARGET(data, size); }
#endif
