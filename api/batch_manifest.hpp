#pragma once
// A batch's work as items: a render request and the file it goes to. A manifest is JSON
// Lines (one item per line; blank lines are skipped) or one JSON array of items. An item
// is a render request (render_request.hpp, the one parser) with two fields more:
//   "output": "thumbs/a.png", or {"path": "thumbs/a.png", ...the request's output options};
//             the format follows the extension (.png, .exr)
//   "view":   "front" | "back" | "left" | "right" | "top" | "three-quarter" (named_view.hpp),
//             framing the scene's bounds; not with "camera"
// Relative scene, probe and output paths resolve against the manifest's folder. Any bad
// item makes the whole manifest bad, the error naming its line (JSON Lines, from 1) or
// index (array, from 0) and the field; so does an output named twice.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"
#include "named_view.hpp"
#include "render_request.hpp"

namespace pem::api {

struct BatchItem {
  size_t index = 0;       // position in the manifest (or the scene x view list), from 0
  std::string label;      // how reports name it: "line 3", "item 2", "Box-front"
  RenderRequest request;  // paths resolved; output.format follows the output's extension
  std::optional<NamedView> view;
  std::filesystem::path output;  // absolute
  // Of the resolved request, view and output options, and the renderer's version: an
  // output stores it, and --resume redoes an output made from anything else.
  std::string request_hash;
  // The probe and scene as the manifest writes them: orders the work so the caches hit,
  // and the shards, the same way on every machine whatever the folder is mounted as.
  std::string order_key;
};

// A manifest's items as JSON, each with its label ("line 3" from 1 for JSON Lines, "item 2"
// from 0 for an array, which a manifest is when its first character is '['). The one
// splitting for `pemrender batch` and POST /v1/batch; InvalidArgument naming the line.
struct ManifestEntry {
  std::string label;
  nlohmann::json item;
};
Expected<std::vector<ManifestEntry>> manifest_entries(const std::string& text);

// An item's "output": a path, or an object with "path" and the request's output options.
// The options come back with the format the path's extension gives (a clash is an error
// naming "output.format").
struct BatchOutputField {
  std::filesystem::path path;
  nlohmann::json options;
};
Expected<BatchOutputField> batch_output_field(const nlohmann::json& item);

// One item from its JSON; relative paths against `folder`. Errors name the field
// ("request.width: ...", "item.output: ...") but not the item.
Expected<BatchItem> parse_batch_item(const nlohmann::json& item, const std::filesystem::path& folder,
                                     const RequestLimits& limits = {});

// Errors: InvalidArgument naming the line or index ("manifest line 3: request.width: ...").
Expected<std::vector<BatchItem>> parse_batch_manifest(const std::string& text, const std::filesystem::path& folder,
                                                      const RequestLimits& limits = {});
// The file's folder is the base of its relative paths; NotFound when it cannot be read.
Expected<std::vector<BatchItem>> read_batch_manifest(const std::filesystem::path& path,
                                                     const RequestLimits& limits = {});

}  // namespace pem::api
