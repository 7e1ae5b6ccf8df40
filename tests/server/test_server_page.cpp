#include <fstream>
#include <regex>
#include <set>

#include "server_fixture.hpp"
#include "web_assets.hpp"

namespace pem::testing {
namespace {

class ServerPage : public ServerTest {};

TEST_F(ServerPage, TheRootServesThePageWithAStrictContentSecurityPolicy) {
  start();
  auto r = client().Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(r->body.find("<title>pemrender</title>"), std::string::npos);
  const std::string csp = r->get_header_value("Content-Security-Policy");
  EXPECT_EQ(csp.rfind("default-src 'none'; script-src 'self'; style-src 'self';", 0), 0u) << csp;
  EXPECT_EQ(csp.find("unsafe"), std::string::npos) << csp;
  EXPECT_EQ(r->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(r->get_header_value("Cache-Control"), "no-cache");
}

TEST_F(ServerPage, AnUnchangedFileIsA304ByItsETag) {
  start();
  auto first = client().Get("/web/page.js");
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 200);
  EXPECT_EQ(first->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  const std::string etag = first->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto again = client().Get("/web/page.js", {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 304);
  EXPECT_TRUE(again->body.empty());
}

TEST_F(ServerPage, EveryEmbeddedFileIsServedAsItIsInServerWeb) {
  start();
  const std::filesystem::path folder = std::filesystem::path(PEM_SOURCE_DIR) / "server/web";
  std::set<std::string> on_disk, embedded;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) on_disk.insert(entry.path().filename());
  for (const server::WebAsset& asset : server::web_assets()) {
    embedded.insert(std::string(asset.name));
    auto r = client().Get("/web/" + std::string(asset.name));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << asset.name;
    std::ifstream in(folder / asset.name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(r->body, bytes) << asset.name;
  }
  EXPECT_EQ(embedded, on_disk);
}

// Self-contained: every file the page names is one of its own, every module it imports too.
TEST_F(ServerPage, ThePageNamesNoFileOutsideItself) {
  const server::WebAsset* index = server::find_web_asset("index.html");
  ASSERT_NE(index, nullptr);
  const std::string html(index->bytes);
  const std::regex reference(R"re((?:src|href)="([^"]*)")re");
  int seen = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference); it != std::sregex_iterator(); ++it) {
    const std::string url = (*it)[1];
    ++seen;
    if (url.rfind("/web/", 0) == 0) EXPECT_NE(server::find_web_asset(url.substr(5)), nullptr) << url;
    else EXPECT_TRUE(url[0] == '#' || url == "/v1/status" || url == "/metrics") << url;
  }
  EXPECT_GE(seen, 3);
  const std::regex import(R"re(from '\./([^']+)')re");
  for (const server::WebAsset& asset : server::web_assets()) {
    // The SVG namespace is a name, not an address anything is fetched from.
    const std::string text = std::regex_replace(std::string(asset.bytes), std::regex(R"(xmlns="[^"]*")"), "");
    EXPECT_EQ(text.find("http://"), std::string::npos) << asset.name;
    EXPECT_EQ(text.find("https://"), std::string::npos) << asset.name;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), import); it != std::sregex_iterator(); ++it)
      EXPECT_NE(server::find_web_asset(std::string((*it)[1])), nullptr) << asset.name << " imports " << (*it)[1];
  }
}

TEST_F(ServerPage, AnUnknownFileIsA404Problem) {
  start();
  auto r = client().Get("/web/missing.js");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(client().Get("/web/../service.cpp")->status, 404);
}

TEST_F(ServerPage, ThePageIsPublicWhenTokensGuardTheApi) {
  const auto tokens = std::filesystem::temp_directory_path() / ("pem-page-tokens-" + std::to_string(::getpid()));
  { std::ofstream(tokens) << "secret\n"; }
  server::ServiceOptions options;
  options.token_file = tokens;
  start(options);
  EXPECT_EQ(client().Get("/")->status, 200);
  EXPECT_EQ(client().Get("/web/page.css")->status, 200);
  EXPECT_EQ(client().Get("/v1/status")->status, 401);
  EXPECT_EQ(client().Get("/v1/status", {{"Authorization", "Bearer secret"}})->status, 200);
  std::filesystem::remove(tokens);
}

TEST_F(ServerPage, PageRequestsAreCountedInMetrics) {
  start();
  ASSERT_EQ(client().Get("/")->status, 200);
  ASSERT_EQ(client().Post("/", "x", "text/plain")->status, 405);
  const std::string metrics = client().Get("/metrics")->body;
  EXPECT_NE(metrics.find("pemrender_http_requests_total{route=\"GET /\",status=\"200\"} 1"), std::string::npos);
  EXPECT_NE(metrics.find("pemrender_http_requests_total{route=\"POST /\",status=\"405\"} 1"), std::string::npos);
}

}  // namespace
}  // namespace pem::testing
