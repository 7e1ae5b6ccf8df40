#pragma once
// A glTF file may name other files only inside its own folder. URIs are checked before any
// reader sees them, decoded exactly as tinygltf decodes them, so the check and the read
// agree on which file is meant.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/expected.hpp"

namespace pem {

// "data:..." (scheme compared case-insensitively): the bytes are inside the URI itself.
bool is_data_uri(std::string_view uri);

// The file a non-data URI names, relative to the glTF file's folder, percent-decoded as
// tinygltf does ('+' becomes a space). InvalidArgument, naming the URI, for an empty URI,
// a URL scheme (http:, file:, ...), an absolute path, a `..` that leaves the folder, a
// malformed %-escape or an encoded NUL.
Expected<std::filesystem::path> resolve_relative_uri(const std::string& uri);

// Whether `path` lies inside `folder` once both are resolved (symbolic links followed,
// `..` removed), so a link inside the folder cannot expose a file outside it.
bool is_inside_folder(const std::filesystem::path& path, const std::filesystem::path& folder);

}  // namespace pem
