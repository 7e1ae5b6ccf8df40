#pragma once
// The folder uploaded probes and scenes are kept in, one entry per content id. Writes go
// to a temporary name first and are renamed into place, so a crash never leaves a
// half-written entry under its id.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "core/expected.hpp"

namespace pem::server {

// Creates the folder, or clears what an upload that did not finish left in it.
Status open_upload_folder(const std::filesystem::path& folder);
Expected<std::string> read_text_file(const std::filesystem::path& path);
// Content ids are 32 lowercase hex digits; anything else never reaches the file system.
bool is_content_id(const std::string& id);

// The records (`<id>.json`) a previous run left in `folder`, each with its id; records that
// do not parse are left out (their uploads are made again when a client needs them).
std::vector<std::pair<std::string, nlohmann::json>> read_records(const std::filesystem::path& folder);
Status write_record(const std::filesystem::path& folder, const std::string& id, const nlohmann::json& record);

}  // namespace pem::server
