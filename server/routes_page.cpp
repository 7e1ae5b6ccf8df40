#include <httplib.h>

#include "problem.hpp"
#include "routes.hpp"
#include "web_assets.hpp"

namespace pem::server {
namespace {

// The page loads only its own files and talks only to this service; renders and pictures
// arrive as blob: URLs (fetched with the token) and the FLIP heatmap as a data: URI.
constexpr const char* kContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

void send_asset(const httplib::Request& req, httplib::Response& res, const WebAsset& asset) {
  res.set_header("ETag", std::string(asset.etag));
  // Names carry no hash, so each load revalidates; an unchanged file costs a 304.
  res.set_header("Cache-Control", "no-cache");
  res.set_header("Content-Security-Policy", kContentSecurityPolicy);
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Referrer-Policy", "no-referrer");
  if (req.get_header_value("If-None-Match") == asset.etag) {
    res.status = 304;
    return;
  }
  res.status = 200;
  res.set_content(std::string(asset.bytes), std::string(web_content_type(asset.name)));
}

}  // namespace

std::vector<Route> page_routes(ServiceState&) {
  return {
      // Public even with --token-file: the page holds no data, and asks for the token its
      // calls to /v1 need.
      {"GET", "/", "GET /",
       [](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         send_asset(req, res, *find_web_asset("index.html"));
       }},
      {"GET", R"(/web/([A-Za-z0-9_.-]+))", "GET /web/{file}",
       [](const httplib::Request& req, httplib::Response& res, RequestContext&) {
         const WebAsset* asset = find_web_asset(std::string(req.matches[1]));
         if (!asset) return send_problem(res, problem(404, "the page has no file \"" + std::string(req.matches[1]) + "\""));
         send_asset(req, res, *asset);
       }},
  };
}

}  // namespace pem::server
