#pragma once
// What is checked on a glTF file's JSON before tinygltf reads anything: the extensions it
// requires, and every URI it would open (renderer/scene/uri_policy.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"

namespace pem {

struct GltfFile {
  std::filesystem::path path;    // as the caller gave it
  std::filesystem::path folder;  // absolute, lexically normal: external URIs resolve inside it
  std::vector<uint8_t> bytes;
  bool binary = false;           // a GLB container (magic "glTF"), else JSON text
};

// NotFound for a missing file, LimitExceeded above max_file_bytes, Io when reading fails.
Expected<GltfFile> read_gltf_file(const std::filesystem::path& file, uint64_t max_file_bytes);

// A GLB's header and chunks, each within the file as the header declares it: tinygltf
// trusts the declared lengths. InvalidArgument naming what is wrong; Unsupported for a
// version other than 2.
Status check_glb_container(const std::vector<uint8_t>& bytes);

// The JSON document (the GLB's JSON chunk); nullopt when the container or the JSON is
// malformed, which tinygltf then reports in its own words.
std::optional<nlohmann::json> gltf_json(const GltfFile& file);

// The extensions glTF files may require here.
bool is_supported_required_extension(const std::string& name);

// Far deeper than any real glTF (its own structure is 6 levels; extras rarely add 10).
inline constexpr size_t kMaxGltfJsonDepth = 256;

// InvalidArgument for a document nested deeper than kMaxGltfJsonDepth; Unsupported for required extensions pemrender lacks (all named; Draco explained);
// InvalidArgument for a refused URI or an image bufferView outside its buffer; NotFound
// for a missing external file; LimitExceeded for one above max_file_bytes.
Status preflight_gltf(const nlohmann::json& document, const std::filesystem::path& folder,
                      uint64_t max_file_bytes);

}  // namespace pem
