// SPDX-License-Identifier: MIT
// Bad input is a clear error naming file, line, key or segment: images
// (ELF, HEX, bin) and case files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "case_file.hpp"
#include "image.hpp"
#include "input_error.hpp"
#include "temp_file.hpp"

using namespace hil;
namespace fs = std::filesystem;

TEST(Image, TruncatedElfIsRejected) {
    const std::string p = write_temp("trunc.elf", std::string("\x7f" "ELF\x01\x01\x01", 7));
    EXPECT_NE(error_of([&] { load_image(p); }).find("truncated ELF header"), std::string::npos);
}

TEST(Image, DirectoryOrMissingFileIsNamed) {
    const fs::path dir = fs::temp_directory_path() / "hil_unit_image_dir";
    fs::create_directories(dir);
    EXPECT_NE(error_of([&] { load_image(dir.string()); }).find("a directory, not an image"), std::string::npos);
    EXPECT_NE(error_of([&] { load_image((dir / "absent.elf").string()); }).find("absent.elf: cannot open image"),
              std::string::npos);
}

TEST(Image, HexChecksumErrorNamesLine) {
    const std::string p = write_temp("bad.hex", ":020000040800F2\n:0400000000400020FF\n:00000001FF\n");
    const std::string e = error_of([&] { load_image(p); });
    EXPECT_NE(e.find(":2: checksum error"), std::string::npos) << e;
}

TEST(Image, HexWithoutEofIsTruncated) {
    const std::string p = write_temp("noeof.hex", ":020000040800F2\n");
    EXPECT_NE(error_of([&] { load_image(p); }).find("truncated Intel HEX"), std::string::npos);
}

TEST(Image, BinaryLargerThanFlashIsRejected) {
    const std::string p = write_temp("big.bin", std::string(200 * 1024, '\x01'));
    EXPECT_NE(error_of([&] { load_image(p); }).find("past the end of the 128 KiB flash"), std::string::npos);
}

TEST(Image, BinaryWithoutVectorTableIsRejected) {
    const std::string p = write_temp("junk.bin", std::string(64, '\x00'));
    EXPECT_NE(error_of([&] { load_image(p); }).find("no valid Cortex-M vector table"), std::string::npos);
}

TEST(Image, ValidHexLoads) {
    // SP 0x20004000, reset 0x08000009, then a Thumb "b ." at 0x08000008.
    const std::string p = write_temp("ok.hex", ":020000040800F2\n:0A0000000040002009000008FEE7A0\n:00000001FF\n");
    const FlashImage img = load_image(p);
    EXPECT_EQ(img.format, "hex");
    EXPECT_EQ(img.initial_sp, 0x20004000u);
    EXPECT_EQ(img.reset_vector, 0x08000009u);
}

TEST(Image, Sha256KnownAnswer) {
    EXPECT_EQ(sha256_hex({'a', 'b', 'c'}), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(CaseFile, UnknownKeyNamesFileLineAndKey) {
    const std::string p = write_temp("unknown.yaml", "name: x\nduration_s: 1\nrefrence: []\n");
    const std::string e = error_of([&] { load_case(p, rigs()); });
    EXPECT_NE(e.find(":3: unknown key 'refrence'"), std::string::npos) << e;
}

TEST(CaseFile, OutOfRangeValueNamesRange) {
    const std::string p = write_temp("range.yaml", "rig_overrides:\n  inertia_kg_m2: -3\n");
    const std::string e = error_of([&] { load_case(p, rigs()); });
    EXPECT_NE(e.find(":2: 'inertia_kg_m2' = -3 is out of range"), std::string::npos) << e;
}

TEST(CaseFile, WrongTypeIsAnError) {
    const std::string p = write_temp("type.yaml", "duration_s: ten\n");
    EXPECT_NE(error_of([&] { load_case(p, rigs()); }).find(":1: 'duration_s' must be a number"), std::string::npos);
}

TEST(CaseFile, UnknownCriterionIsAnError) {
    const std::string p = write_temp("crit.yaml", "criteria:\n  rise_time: {max: 1}\n");
    EXPECT_NE(error_of([&] { load_case(p, rigs()); }).find(":2: unknown criterion 'rise_time'"), std::string::npos);
}
