#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

class ServerStatus : public ServerTest {};

TEST_F(ServerStatus, StatusNamesTheDeviceTheQueueAndEveryCache) {
  server::ServiceOptions options;
  options.queue_length = 5;
  options.concurrent_renders = 3;
  start(options);
  auto r = client().Get("/v1/status");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  const auto j = body_json(r);
  EXPECT_EQ(j["device"]["name"], gpu().info().name);
  EXPECT_EQ(j["device"]["type"], gpu().info().type);
  EXPECT_EQ(j["device"]["unavailable"], "");
  EXPECT_EQ(j["device"]["recreations"], 0);
  EXPECT_EQ(j["queue"], (nlohmann::json{{"depth", 0}, {"capacity", 5}, {"running", 0}, {"workers", 3}}));
  std::vector<std::string> caches;
  for (const auto& c : j["caches"]) caches.push_back(c["name"]);
  EXPECT_EQ(caches, (std::vector<std::string>{"probes", "lighting", "scenes", "shadow_maps", "results"}));
  EXPECT_EQ(j["stored"], (nlohmann::json{{"probes", 0}, {"scenes", 0}}));
  EXPECT_EQ(j["limits"]["lights"], options.limits.lights);
  EXPECT_FALSE(j["draining"].get<bool>());
}

TEST_F(ServerStatus, StatusCountsUploadsAndCacheUse) {
  start();
  ASSERT_EQ(client().Post("/v1/probes", small_probe_exr(), "image/x-exr")->status, 201);
  ASSERT_EQ(client().Post("/v1/scenes", two_quads_parts())->status, 201);
  const nlohmann::json request{{"width", 32}, {"height", 32}, {"quality", "draft"}};
  ASSERT_EQ(client().Post("/v1/renders", request.dump(), "application/json")->status, 200);
  ASSERT_EQ(client().Post("/v1/renders", request.dump(), "application/json")->status, 200);
  const auto j = body_json(client().Get("/v1/status"));
  EXPECT_EQ(j["stored"], (nlohmann::json{{"probes", 1}, {"scenes", 1}}));
  for (const auto& c : j["caches"])
    if (c["name"] == "results") {
      EXPECT_EQ(c["entries"], 1);
      EXPECT_EQ(c["hits"], 1);
      EXPECT_GT(c["bytes"].get<uint64_t>(), 0u);
      EXPECT_LE(c["bytes"].get<uint64_t>(), c["budget_bytes"].get<uint64_t>());
    }
}

}  // namespace
}  // namespace pem::testing
