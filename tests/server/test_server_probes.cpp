#include <cmath>
#include <limits>

#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

class ServerProbes : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    start();
  }
};

TEST_F(ServerProbes, UploadReturns201WithTheProbesFigures) {
  auto r = client().Post("/v1/probes", small_probe_exr(), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201);
  const auto j = body_json(r);
  EXPECT_EQ(j["id"].get<std::string>().size(), 32u);
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["height"], 32);
  EXPECT_GT(j["peak"].get<double>(), j["mean"].get<double>());
  EXPECT_GT(j["energy"][1].get<double>(), 0.0);
  EXPECT_EQ(r->get_header_value("Location"), "/v1/probes/" + j["id"].get<std::string>());
}

TEST_F(ServerProbes, TheSameBytesGetTheSameIdWith200) {
  const std::string probe = small_probe_exr();
  auto first = client().Post("/v1/probes", probe, "image/x-exr");
  auto second = client().Post("/v1/probes", probe, "application/octet-stream");
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->status, 201);
  EXPECT_EQ(second->status, 200);
  EXPECT_EQ(body_json(first)["id"], body_json(second)["id"]);
}

TEST_F(ServerProbes, DifferentBytesGetDifferentIds) {
  auto a = client().Post("/v1/probes", small_probe_exr(0.2f), "image/x-exr");
  auto b = client().Post("/v1/probes", small_probe_exr(0.3f), "image/x-exr");
  ASSERT_TRUE(a && b);
  EXPECT_NE(body_json(a)["id"], body_json(b)["id"]);
}

TEST_F(ServerProbes, GetReturnsTheMetadata) {
  const std::string id = body_json(client().Post("/v1/probes", small_probe_exr(), "image/x-exr"))["id"];
  auto r = client().Get("/v1/probes/" + id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_json(r)["id"], id);
  EXPECT_TRUE(body_json(r)["cached_light_counts"].empty());
}

TEST_F(ServerProbes, TheDefaultProbeIsServedUnderItsName) {
  auto r = client().Get("/v1/probes/default");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_GT(body_json(r)["peak"].get<double>(), 0.0);
}

TEST_F(ServerProbes, LightsAreTheMedianCutOfTheProbe) {
  const std::string id = body_json(client().Post("/v1/probes", small_probe_exr(), "image/x-exr"))["id"];
  auto r = client().Get("/v1/probes/" + id + "/lights?lights=4");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto j = body_json(r);
  EXPECT_EQ(j["file"], id);
  ASSERT_EQ(j["lights"].size(), 4u);
  double energy = 0.0;
  for (const auto& light : j["lights"]) energy += light["energy"][1].get<double>();
  EXPECT_NEAR(energy, j["energy"][1].get<double>(), 1e-6 * energy);
}

TEST_F(ServerProbes, APartitionPictureIsAPngOfTheProbesSize) {
  auto r = client().Get("/v1/probes/default/partition.png?lights=8");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  ASSERT_GT(r->body.size(), 24u);
  const auto* b = reinterpret_cast<const uint8_t*>(r->body.data());
  const uint32_t width = (uint32_t(b[16]) << 24) | (uint32_t(b[17]) << 16) | (uint32_t(b[18]) << 8) | b[19];
  EXPECT_EQ(width, body_json(client().Get("/v1/probes/default"))["width"].get<uint32_t>());
}

TEST_F(ServerProbes, ALightCountThatIsNoNumberIs400) {
  auto r = client().Get("/v1/probes/default/lights?lights=many");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(body_json(r)["field"], "lights");
}

TEST_F(ServerProbes, MoreLightsThanTheLimitIs413) {
  auto r = client().Get("/v1/probes/default/lights?lights=100000");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

TEST_F(ServerProbes, DeleteForgetsTheProbe) {
  const std::string id = body_json(client().Post("/v1/probes", small_probe_exr(), "image/x-exr"))["id"];
  auto deleted = client().Delete("/v1/probes/" + id);
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 204);
  auto r = client().Get("/v1/probes/" + id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
}

TEST_F(ServerProbes, AnUnknownIdIs404WithAProblem) {
  auto r = client().Get("/v1/probes/0123456789abcdef0123456789abcdef");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  const auto j = body_json(r);
  EXPECT_EQ(j["status"], 404);
  EXPECT_EQ(j["title"], "Not Found");
  EXPECT_NE(j["detail"].get<std::string>().find("0123456789abcdef"), std::string::npos);
}

TEST_F(ServerProbes, BytesThatAreNoProbeAre422NamingWhy) {
  auto r = client().Post("/v1/probes", std::string("this is not an image"), "application/octet-stream");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("Radiance"), std::string::npos);
}

TEST_F(ServerProbes, ANaNTexelIs422NamingIt) {
  Image probe = smooth_probe(64);
  probe.pixels[100] = std::numeric_limits<float>::quiet_NaN();
  auto bytes = encode_image(probe, {ImageFormat::Exr});
  ASSERT_TRUE(bytes.ok());
  auto r = client().Post("/v1/probes", bytes_of(*bytes), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  const std::string detail = body_json(r)["detail"];
  EXPECT_TRUE(detail.find("NaN") != std::string::npos || detail.find("finite") != std::string::npos) << detail;
}

TEST_F(ServerProbes, ATruncatedProbeIs422) {
  const std::string probe = small_probe_exr();
  auto r = client().Post("/v1/probes", probe.substr(0, probe.size() / 2), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
}

TEST_F(ServerProbes, AWrongMediaTypeIs415) {
  auto r = client().Post("/v1/probes", small_probe_exr(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
  EXPECT_EQ(body_json(r)["status"], 415);
}

TEST_F(ServerProbes, AnEmptyBodyIs400) {
  auto r = client().Post("/v1/probes", std::string(), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
}

TEST_F(ServerProbes, AnotherMethodOnTheRouteIs405WithAllow) {
  auto r = client().Put("/v1/probes", std::string("x"), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST");
  EXPECT_EQ(body_json(r)["status"], 405);
}

class ServerProbeLimits : public ServerTest {};

TEST_F(ServerProbeLimits, AProbeWithMoreTexelsThanTheLimitIs413) {
  server::ServiceOptions options;
  options.limits.probe_pixels = 64 * 32 - 1;
  start(options);
  auto r = client().Post("/v1/probes", small_probe_exr(), "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

TEST_F(ServerProbeLimits, ABodyOverTheLimitIs413) {
  server::ServiceOptions options;
  const std::string probe = small_probe_exr();
  options.limits.body_bytes = probe.size() - 1;
  start(options);
  auto r = client().Post("/v1/probes", probe, "image/x-exr");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
}

}  // namespace
}  // namespace pem::testing
