#include "image/image_io.hpp"
#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

class ServerRenders : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    start();
    probe_ = body_json(client().Post("/v1/probes", small_probe_exr(), "image/x-exr"))["id"];
    scene_ = body_json(client().Post("/v1/scenes", two_quads_parts()))["id"];
  }

  nlohmann::json request(uint32_t size = 48) const {
    return {{"scene", scene_}, {"probe", probe_}, {"width", size}, {"height", size}, {"quality", "draft"}};
  }

  httplib::Result render(const nlohmann::json& body, const httplib::Headers& headers = {}) {
    return client().Post("/v1/renders", headers, body.dump(), "application/json");
  }

  std::string probe_, scene_;
};

bool is_png(const std::string& b) { return b.size() > 8 && b.compare(1, 3, "PNG") == 0; }
bool is_exr(const std::string& b) { return b.size() > 4 && uint8_t(b[0]) == 0x76 && uint8_t(b[1]) == 0x2f; }

// A rendered PNG that is not one flat colour.
bool has_detail(const std::string& png) {
  const auto path = std::filesystem::temp_directory_path() / ("pem-server-" + std::to_string(::getpid()) + ".png");
  { std::ofstream(path, std::ios::binary) << png; }
  auto image = read_image(path);
  std::filesystem::remove(path);
  if (!image.ok()) return false;
  float lo = 1e30f, hi = -1e30f;
  for (float v : image->pixels) lo = std::min(lo, v), hi = std::max(hi, v);
  return hi - lo > 0.05f;
}

TEST_F(ServerRenders, ARenderOfUploadedInputsIsAPng) {
  auto r = render(request());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  EXPECT_TRUE(is_png(r->body));
  EXPECT_TRUE(has_detail(r->body));
  EXPECT_FALSE(r->get_header_value("X-Render-Ms").empty());
  const std::string timing = r->get_header_value("Server-Timing");
  for (const char* stage : {"queue;dur=", "probe;dur=", "lighting;dur=", "shadow-maps;dur=", "shading;dur=", "encode;dur="})
    EXPECT_NE(timing.find(stage), std::string::npos) << stage << " in " << timing;
}

TEST_F(ServerRenders, TheDefaultsRenderUnderTheirId) {
  auto r = render({{"scene", "default"}, {"probe", "default"}, {"width", 32}, {"height", 32}, {"quality", "draft"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(is_png(r->body));
}

TEST_F(ServerRenders, AcceptExrGivesAnExr) {
  auto r = render(request(), {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/x-exr");
  EXPECT_TRUE(is_exr(r->body));
}

TEST_F(ServerRenders, TheRequestsFormatWinsOverAccept) {
  auto body = request();
  body["output"] = {{"format", "png"}};
  auto r = render(body, {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
}

TEST_F(ServerRenders, AnAcceptAllowingNeitherFormatIs406) {
  auto r = render(request(), {{"Accept", "text/html"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 406);
}

TEST_F(ServerRenders, IfNoneMatchWithTheETagIs304) {
  auto first = render(request());
  ASSERT_TRUE(first);
  const std::string etag = first->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto second = render(request(), {{"If-None-Match", etag}});
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 304);
  EXPECT_TRUE(second->body.empty());
}

TEST_F(ServerRenders, TheETagChangesWithTheRequest) {
  auto a = render(request(48));
  auto b = render(request(40));
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->get_header_value("ETag"), b->get_header_value("ETag"));
}

TEST_F(ServerRenders, ARepeatedRequestComesFromTheResultCache) {
  auto first = render(request());
  auto second = render(request());
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->get_header_value("X-Result-Cache"), "miss");
  EXPECT_EQ(second->get_header_value("X-Result-Cache"), "hit");
  EXPECT_EQ(first->body, second->body);
}

TEST_F(ServerRenders, TheSecondRenderOfAProbeIsAPemCacheHit) {
  auto first = render(request(48));
  auto second = render(request(40));
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->get_header_value("X-PEM-Cache"), "miss");
  EXPECT_EQ(second->get_header_value("X-PEM-Cache"), "hit");
  const std::string metrics = client().Get("/metrics")->body;
  EXPECT_NE(metrics.find("pemrender_cache_builds_total{cache=\"lighting\"} 1\n"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("pemrender_cache_hits_total{cache=\"lighting\"} 1\n"), std::string::npos);
  auto probe = body_json(client().Get("/v1/probes/" + probe_));
  EXPECT_EQ(probe["cached_light_counts"], nlohmann::json::array({8}));
}

TEST_F(ServerRenders, AnUnknownSceneIs404NamingTheField) {
  auto body = request();
  body["scene"] = "0123456789abcdef0123456789abcdef";
  auto r = render(body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(body_json(r)["field"], "scene");
}

TEST_F(ServerRenders, AScenePathIsNotAnId) {
  auto body = request();
  body["scene"] = "/etc/passwd";
  auto r = render(body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(body_json(r)["field"], "scene");
}

TEST_F(ServerRenders, MalformedJsonIs400) {
  auto r = client().Post("/v1/renders", std::string("{\"width\": "), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
}

TEST_F(ServerRenders, ABadFieldIs400WithItsPath) {
  auto body = request();
  body["camera"] = {{"position", {0, 1}}, {"target", {0, 0, 0}}};
  auto r = render(body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body_json(r)["field"].get<std::string>().rfind("camera", 0), 0u) << r->body;
}

TEST_F(ServerRenders, AnUnknownFieldIs400NamingIt) {
  auto body = request();
  body["lightz"] = 3;
  auto r = render(body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("lightz"), std::string::npos);
}

TEST_F(ServerRenders, AWrongMediaTypeIs415) {
  auto r = client().Post("/v1/renders", request().dump(), "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
}

TEST_F(ServerRenders, GetOnRendersIs405) {
  auto r = client().Get("/v1/renders");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
}

TEST_F(ServerRenders, AnUnknownRouteIs404WithAProblem) {
  auto r = client().Get("/v1/nothing-here");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
}

TEST_F(ServerRenders, TheOneShotMultipartCallRendersUploadedInputs) {
  httplib::MultipartFormDataItems parts = {
      {"scene", two_quads_gltf(), "scene.gltf", "model/gltf+json"},
      {"quads.bin", two_quads_bin(), "quads.bin", "application/octet-stream"},
      {"probe", small_probe_exr(0.4f), "probe.exr", "image/x-exr"},
      {"request", nlohmann::json{{"width", 32}, {"height", 32}, {"quality", "draft"}}.dump(), "", "application/json"}};
  auto r = client().Post("/v1/render", parts);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(is_png(r->body));
}

class ServerRenderLimits : public ServerTest {};

TEST_F(ServerRenderLimits, MoreOutputPixelsThanTheLimitIs413NamingTheField) {
  server::ServiceOptions options;
  options.limits.output_pixels = 1000;
  start(options);
  auto r = client().Post("/v1/renders", nlohmann::json{{"width", 64}, {"height", 64}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(body_json(r)["field"], "width");
}

TEST_F(ServerRenderLimits, MoreLightsThanTheLimitIs413) {
  server::ServiceOptions options;
  options.limits.lights = 16;
  start(options);
  auto r = client().Post("/v1/renders", nlohmann::json{{"width", 32}, {"height", 32}, {"lights", 17}}.dump(),
                         "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(body_json(r)["field"], "lights");
}

TEST_F(ServerRenderLimits, PredictedWorkOverTheBudgetIsRefusedBeforeItStarts) {
  server::ServiceOptions options;
  options.limits.work_units = 1'000'000;
  start(options);
  auto r = client().Post("/v1/renders",
                         nlohmann::json{{"width", 256}, {"height", 256}, {"quality", "high"}}.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("predicted work"), std::string::npos);
  EXPECT_NE(client().Get("/metrics")->body.find("pemrender_refusals_total{reason=\"over_limit\"} 1"), std::string::npos);
}

}  // namespace
}  // namespace pem::testing
