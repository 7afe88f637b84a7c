// SPDX-License-Identifier: MIT
// A file with the given content in the temporary folder, for tests that read files.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

inline std::string write_temp(const std::string &name, const std::string &content) {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / ("hil_unit_" + name);
    std::ofstream(p, std::ios::binary) << content;
    return p.string();
}
