#include "web_assets.hpp"

#include <algorithm>

namespace pem::server {

const WebAsset* find_web_asset(std::string_view name) {
  const auto all = web_assets();
  const auto it = std::find_if(all.begin(), all.end(), [&](const WebAsset& a) { return a.name == name; });
  return it == all.end() ? nullptr : &*it;
}

std::string_view web_content_type(std::string_view name) {
  const auto dot = name.rfind('.');
  const std::string_view ext = dot == std::string_view::npos ? std::string_view{} : name.substr(dot + 1);
  if (ext == "html") return "text/html; charset=utf-8";
  if (ext == "css") return "text/css; charset=utf-8";
  if (ext == "js") return "text/javascript; charset=utf-8";
  if (ext == "svg") return "image/svg+xml";
  if (ext == "png") return "image/png";
  return "application/octet-stream";
}

}  // namespace pem::server
