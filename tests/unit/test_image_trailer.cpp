// SPDX-License-Identifier: MIT
// The gate's image trailer check: a sealed image passes; an unsealed image, a length
// that does not reach the trailer, and one flipped bit anywhere each fail, saying why.
// The CRC is checked against the standard's own check value, and the flight images
// the build sealed (with Python's zlib) against this independent implementation.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "image.hpp"
#include "image_trailer.hpp"
#include "image_trailer_layout.hpp"

namespace {

void put_le32(std::vector<uint8_t> &v, uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<uint8_t>(x >> (8 * i)));
}

// "123456789" sealed with its published CRC-32 (0xCBF43926), not one computed here.
hil::FlashImage sealed_check_string() {
    hil::FlashImage img;
    img.format = "bin";
    const char *text = "123456789";
    img.flash.assign(text, text + 9);
    put_le32(img.flash, image_trailer::kMagic);
    put_le32(img.flash, 9);
    put_le32(img.flash, image_trailer::kCrcCheckValue);
    return img;
}

// The firmware build tree beside this test binary (build/bin/unit_tests -> build/firmware).
std::filesystem::path firmware_dir() {
    return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "firmware";
}

}  // namespace

TEST(ImageTrailer, Crc32MatchesTheStandardCheckValue) {
    const char *text = "123456789";
    EXPECT_EQ(hil::crc32_iso_hdlc(reinterpret_cast<const uint8_t *>(text), 9), image_trailer::kCrcCheckValue);
    EXPECT_EQ(hil::crc32_iso_hdlc(nullptr, 0), 0u);
}

TEST(ImageTrailer, SealedImagePasses) {
    std::string why = "stale";
    EXPECT_TRUE(hil::check_image_trailer(sealed_check_string(), why)) << why;
    EXPECT_EQ(why, "");
}

TEST(ImageTrailer, EveryFlippedBitFails) {
    const hil::FlashImage good = sealed_check_string();
    for (size_t byte = 0; byte < good.flash.size(); ++byte) {
        for (int bit = 0; bit < 8; ++bit) {
            hil::FlashImage bad = good;
            bad.flash[byte] ^= static_cast<uint8_t>(1u << bit);
            std::string why;
            EXPECT_FALSE(hil::check_image_trailer(bad, why)) << "byte " << byte << " bit " << bit;
            EXPECT_FALSE(why.empty());
        }
    }
}

TEST(ImageTrailer, UnsealedImageSaysSo) {
    hil::FlashImage img = sealed_check_string();
    img.flash.resize(img.flash.size() - 4);  // no CRC word: the magic is no longer 12 bytes from the end
    std::string why;
    EXPECT_FALSE(hil::check_image_trailer(img, why));
    EXPECT_NE(why.find("no image trailer"), std::string::npos) << why;
}

TEST(ImageTrailer, WrongLengthSaysSo) {
    hil::FlashImage img = sealed_check_string();
    img.flash[img.flash.size() - 8] = 8;  // length 8, but 9 bytes precede the trailer
    std::string why;
    EXPECT_FALSE(hil::check_image_trailer(img, why));
    EXPECT_NE(why.find("length 8 bytes, but 9 bytes precede it"), std::string::npos) << why;
}

TEST(ImageTrailer, FlippedDataSaysCrc) {
    hil::FlashImage img = sealed_check_string();
    img.flash[4] ^= 0x01;
    std::string why;
    EXPECT_FALSE(hil::check_image_trailer(img, why));
    EXPECT_NE(why.find("differs from the trailer's 0xCBF43926"), std::string::npos) << why;
}

TEST(ImageTrailer, TooShortSaysSo) {
    hil::FlashImage img;
    img.flash = {1, 2, 3};
    std::string why;
    EXPECT_FALSE(hil::check_image_trailer(img, why));
    EXPECT_NE(why.find("too short"), std::string::npos) << why;
}

TEST(ImageTrailer, FlightImagesAreSealedAndTheBitflipImageIsNot) {
    const auto dir = firmware_dir();
    if (!std::filesystem::exists(dir / "flight.elf")) GTEST_SKIP() << "no firmware build at " << dir;
    for (const char *name : {"flight.elf", "flight.bin", "flight.hex"}) {
        std::string why;
        EXPECT_TRUE(hil::check_image_trailer(hil::load_image((dir / name).string()), why)) << name << ": " << why;
    }
    std::string why;
    EXPECT_FALSE(hil::check_image_trailer(hil::load_image((dir / "flight_bitflip.bin").string()), why));
    EXPECT_NE(why.find("altered after it was sealed"), std::string::npos) << why;
}
