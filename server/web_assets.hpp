#pragma once
// The page's files (server/web/), embedded at build time by cmake/embed_files.cmake, so an
// installed binary serves GET / without a path to look in.
#include <span>
#include <string_view>

namespace pem::server {

struct WebAsset {
  std::string_view name;   // the file's name in server/web/, e.g. "page.js"
  std::string_view bytes;
  std::string_view etag;   // a quoted hash of the bytes
};

std::span<const WebAsset> web_assets();

// The asset named `name`, or null.
const WebAsset* find_web_asset(std::string_view name);

// By the name's extension (HTML, CSS, JavaScript, SVG, PNG); anything else is octet-stream.
std::string_view web_content_type(std::string_view name);

}  // namespace pem::server
