#pragma once
// Files that appear whole or not at all: written under a temporary name in the same folder
// and renamed into place, so a crash or a kill never leaves a truncated file under the
// final name (uploads, batch outputs, goldens).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/expected.hpp"

namespace pem::api {

// Temporary names start with this; a folder's leftovers from a killed process are the
// entries with it.
inline constexpr const char* kStagingPrefix = ".staging-";

// A fresh, private name beside `final_path` for building an entry before its rename.
std::filesystem::path staging_path(const std::filesystem::path& final_path);
bool is_staging_name(const std::string& file_name);
// Writes `bytes` to `path` through staging_path(path) and a rename.
Status write_file_atomically(const std::filesystem::path& path, std::span<const uint8_t> bytes);

}  // namespace pem::api
