#pragma once
// Files that appear whole or not at all: written under a temporary name in the same folder,
// flushed to disk and renamed into place, so a crash, a kill or a power cut never leaves a
// truncated file under the final name (uploads, goldens, batch outputs).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "core/expected.hpp"

namespace pem::api {

// A fresh, private name beside `final_path` for building an entry before its rename:
// ".<final name>.partial-<pid>-<n>", hidden, and matched by no "*.png" or "<id>.json".
std::filesystem::path staging_path(const std::filesystem::path& final_path);
// The final name a staging name was made for; nothing for any other name. A folder's
// leftovers from a killed process are the entries with one.
std::optional<std::string> staged_for(const std::string& file_name);
// Writes `bytes` to staging_path(path), flushes it to disk and renames it over `path`;
// the staging file is removed on failure (Io naming the path).
Status write_file_atomically(const std::filesystem::path& path, std::span<const uint8_t> bytes);

}  // namespace pem::api
