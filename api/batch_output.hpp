#pragma once
// The files a batch writes. An interrupted batch leaves whole outputs only: each is
// written to a hidden partial file beside it (".<name>.partial-<pid>-<n>", which no
// "*.png" matches), flushed to disk, then renamed over the output. The request hash
// travels inside the image (PNG tEXt, EXR header attribute), so an output and what made
// it land together, and no sidecar can disagree with its image.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "batch_manifest.hpp"
#include "core/expected.hpp"

namespace pem::api {

// The name of the text in every output that holds its item's request_hash.
inline constexpr const char* kRequestHashText = "pemrender:request_hash";

// The output exists, holds item.request_hash, and is newer than the scene and probe
// files ("default" has none). A .gltf's external buffers and images are not compared.
bool output_up_to_date(const BatchItem& item);

// Creates the output's folder, writes the partial file and renames it into place; the
// partial file is removed on failure (Io naming the path).
Status write_output_atomically(const std::filesystem::path& output, std::span<const uint8_t> bytes);

// Deletes the partial files that a killed run left beside these items' outputs, and no
// others (a shard on another machine may be writing into the same folder); how many.
size_t remove_partial_outputs(const std::vector<BatchItem>& items);

}  // namespace pem::api
