// SPDX-License-Identifier: MIT
// Image loading: ELF32 (ARM, little-endian; PT_LOAD segments placed at their
// load address), Intel HEX (checksummed records 00-05), raw binary at flash
// base. Every byte must land in flash; the vector table must be plausible.
#include "image.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "case_file.hpp"

namespace hil {

namespace {

std::vector<uint8_t> read_file(const std::string &path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": a directory, not an image");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(path + ": cannot open image");
    const std::streamoff size = in.tellg();
    if (size < 0) throw InputError(path + ": cannot read image");
    if (size > 16 * 1024 * 1024) throw InputError(path + ": larger than 16 MiB; not an image for a 128 KiB part");
    std::vector<uint8_t> d(static_cast<size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char *>(d.data()), size)) throw InputError(path + ": cannot read image");
    return d;
}

std::string hex32(uint32_t v) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%08X", v);
    return b;
}

// Places bytes at a load address (flash or its alias at 0).
void place(FlashImage &img, const std::string &path, uint32_t addr, const uint8_t *data, size_t n, const std::string &what) {
    if (n == 0) return;
    uint32_t off;
    if (addr >= kFlashBase && addr - kFlashBase < kFlashSize) off = addr - kFlashBase;
    else if (addr < kFlashSize) off = addr;  // boot alias
    else throw InputError(path + ": " + what + " at " + hex32(addr) + " lies outside flash (" + hex32(kFlashBase) + "-" + hex32(kFlashBase + kFlashSize - 1) + ")");
    if (off + n > kFlashSize) throw InputError(path + ": " + what + " at " + hex32(addr) + " (" + std::to_string(n) + " bytes) runs past the end of the 128 KiB flash");
    if (img.flash.size() < off + n) img.flash.resize(off + n, 0xFF);
    std::memcpy(img.flash.data() + off, data, n);
}

template <typename T> T le(const std::vector<uint8_t> &d, size_t off) {
    T v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(d[off + i]) << (8 * i));
    return v;
}

void load_elf(FlashImage &img, const std::string &path, const std::vector<uint8_t> &d) {
    if (d.size() < 52) throw InputError(path + ": truncated ELF header (" + std::to_string(d.size()) + " bytes)");
    if (d[4] != 1) throw InputError(path + ": not a 32-bit ELF (EI_CLASS " + std::to_string(d[4]) + ")");
    if (d[5] != 1) throw InputError(path + ": not a little-endian ELF");
    const uint16_t machine = le<uint16_t>(d, 18);
    if (machine != 40) throw InputError(path + ": ELF machine " + std::to_string(machine) + " is not ARM (40)");
    const uint32_t phoff = le<uint32_t>(d, 28);
    const uint16_t phentsize = le<uint16_t>(d, 42), phnum = le<uint16_t>(d, 44);
    if (phentsize != 32 || phnum == 0 || phoff > d.size() || phnum * 32ull > d.size() - phoff)
        throw InputError(path + ": program header table out of the file or malformed (phoff " + std::to_string(phoff) + ", phnum " + std::to_string(phnum) + ")");
    bool any = false;
    for (unsigned i = 0; i < phnum; ++i) {
        const size_t ph = phoff + 32u * i;
        const uint32_t type = le<uint32_t>(d, ph), offset = le<uint32_t>(d, ph + 4), vaddr = le<uint32_t>(d, ph + 8);
        const uint32_t paddr = le<uint32_t>(d, ph + 12), filesz = le<uint32_t>(d, ph + 16), memsz = le<uint32_t>(d, ph + 20);
        if (type != 1) continue;  // PT_LOAD only
        const std::string what = "segment " + std::to_string(i);
        if (static_cast<uint64_t>(offset) + filesz > d.size()) throw InputError(path + ": " + what + " data (offset " + std::to_string(offset) + ", " + std::to_string(filesz) + " bytes) is beyond the end of the file: truncated ELF");
        if (memsz > filesz) {  // zero-initialised part must live in SRAM
            const uint32_t z = vaddr + filesz;
            const bool in_ram = z >= kSramBase && static_cast<uint64_t>(vaddr) + memsz <= kSramBase + kSramSize;
            if (!in_ram && filesz == 0) throw InputError(path + ": " + what + " (" + std::to_string(memsz) + " bytes at " + hex32(vaddr) + ") lies outside the 16 KiB SRAM at " + hex32(kSramBase));
        }
        if (filesz > 0 && vaddr >= kSramBase && static_cast<uint64_t>(vaddr) + memsz > kSramBase + kSramSize)
            throw InputError(path + ": " + what + " at " + hex32(vaddr) + " (" + std::to_string(memsz) + " bytes) overflows the 16 KiB SRAM");
        place(img, path, paddr, d.data() + offset, filesz, what);
        any = any || filesz > 0;
    }
    if (!any) throw InputError(path + ": ELF has no loadable bytes");
}

int hexval(const std::string &s, size_t pos, const std::string &path, int line) {
    if (pos + 2 > s.size() || !std::isxdigit(static_cast<unsigned char>(s[pos])) || !std::isxdigit(static_cast<unsigned char>(s[pos + 1])))
        throw InputError(path + ":" + std::to_string(line) + ": malformed Intel HEX record");
    return std::stoi(s.substr(pos, 2), nullptr, 16);
}

void load_hex(FlashImage &img, const std::string &path, const std::vector<uint8_t> &d) {
    std::istringstream in(std::string(d.begin(), d.end()));
    std::string s;
    uint32_t base = 0;
    int line = 0;
    bool eof = false;
    while (std::getline(in, s)) {
        ++line;
        while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
        if (s.empty()) continue;
        if (eof) throw InputError(path + ":" + std::to_string(line) + ": data after the end-of-file record");
        if (s[0] != ':' || s.size() < 11) throw InputError(path + ":" + std::to_string(line) + ": not an Intel HEX record");
        const int n = hexval(s, 1, path, line);
        if (s.size() != static_cast<size_t>(11 + 2 * n)) throw InputError(path + ":" + std::to_string(line) + ": record length does not match its byte count");
        std::vector<uint8_t> rec;
        unsigned sum = 0;
        for (size_t i = 1; i < s.size(); i += 2) {
            const int b = hexval(s, i, path, line);
            rec.push_back(static_cast<uint8_t>(b));
            sum += static_cast<unsigned>(b);
        }
        if ((sum & 0xFF) != 0) throw InputError(path + ":" + std::to_string(line) + ": checksum error");
        const uint32_t addr = static_cast<uint32_t>(rec[1] << 8 | rec[2]);
        const int type = rec[3];
        const uint8_t *data = rec.data() + 4;
        switch (type) {
        case 0: place(img, path, base + addr, data, static_cast<size_t>(n), "HEX line " + std::to_string(line)); break;
        case 1: eof = true; break;
        case 2: base = static_cast<uint32_t>((data[0] << 8 | data[1]) << 4); break;
        case 4: base = static_cast<uint32_t>(data[0] << 24 | data[1] << 16); break;
        case 3: case 5: break;  // start address: the core boots from the vector table anyway
        default: throw InputError(path + ":" + std::to_string(line) + ": unknown record type " + std::to_string(type));
        }
    }
    if (!eof) throw InputError(path + ": no end-of-file record: truncated Intel HEX");
    if (img.flash.empty()) throw InputError(path + ": HEX file has no data records");
}

}  // namespace

FlashImage load_image(const std::string &path) { return parse_image(read_file(path), path); }

FlashImage parse_image(const std::vector<uint8_t> &d, const std::string &path) {
    FlashImage img;
    img.sha256 = sha256_hex(d);
    if (d.empty()) throw InputError(path + ": empty image");
    if (d.size() >= 4 && d[0] == 0x7F && d[1] == 'E' && d[2] == 'L' && d[3] == 'F') {
        img.format = "elf";
        load_elf(img, path, d);
    } else if (d[0] == ':') {
        img.format = "hex";
        load_hex(img, path, d);
    } else {
        img.format = "bin";
        place(img, path, kFlashBase, d.data(), d.size(), "binary image");
    }
    if (img.flash.size() < 8) throw InputError(path + ": image too small to hold a vector table");
    img.initial_sp = le<uint32_t>(img.flash, 0);
    img.reset_vector = le<uint32_t>(img.flash, 4);
    const bool sp_ok = img.initial_sp > kSramBase && img.initial_sp <= kSramBase + kSramSize && (img.initial_sp & 3u) == 0;
    const uint32_t reset = img.reset_vector & ~1u;
    const bool reset_ok = (img.reset_vector & 1u) &&
                          ((reset >= kFlashBase && reset < kFlashBase + img.flash.size()) || reset < img.flash.size());
    if (!sp_ok || !reset_ok)
        throw InputError(path + ": no valid Cortex-M vector table at flash start (initial SP " + hex32(img.initial_sp) +
                         (sp_ok ? "" : " not in SRAM") + ", reset vector " + hex32(img.reset_vector) +
                         (reset_ok ? "" : " not an odd Thumb address inside the image") + ")");
    return img;
}

// SHA-256, FIPS 180-4.
std::string sha256_hex(const std::vector<uint8_t> &data) {
    static const uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5, 0xd807aa98,
        0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786,
        0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8,
        0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13,
        0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819,
        0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a,
        0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    std::vector<uint8_t> m(data);
    const uint64_t bits = static_cast<uint64_t>(data.size()) * 8;
    m.push_back(0x80);
    while (m.size() % 64 != 56) m.push_back(0);
    for (int i = 7; i >= 0; --i) m.push_back(static_cast<uint8_t>(bits >> (8 * i)));
    const auto rotr = [](uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
    for (size_t blk = 0; blk < m.size(); blk += 64) {
        uint32_t w[64];
        for (int i = 0; i < 16; ++i)
            w[i] = static_cast<uint32_t>(m[blk + 4 * i] << 24 | m[blk + 4 * i + 1] << 16 | m[blk + 4 * i + 2] << 8 | m[blk + 4 * i + 3]);
        for (int i = 16; i < 64; ++i) {
            const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
            const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
            w[i] = w[i - 16] + s0 + w[i - 7] + s1;
        }
        uint32_t a = h[0], b = h[1], c = h[2], dd = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
        for (int i = 0; i < 64; ++i) {
            const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
            const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
            hh = g; g = f; f = e; e = dd + t1; dd = c; c = b; b = a; a = t1 + t2;
        }
        h[0] += a; h[1] += b; h[2] += c; h[3] += dd; h[4] += e; h[5] += f; h[6] += g; h[7] += hh;
    }
    char out[65];
    for (int i = 0; i < 8; ++i) std::snprintf(out + 8 * i, 9, "%08x", h[i]);
    return out;
}

}  // namespace hil
