#include <future>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "served_process.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

TEST(ServedProcess, SigtermFinishesTheRenderInFlightAndExitsZero) {
  ServedProcess served({});
  ASSERT_TRUE(served.started());
  auto render = std::async(std::launch::async, [&] {
    const nlohmann::json body{{"width", 256}, {"height", 256}, {"quality", "balanced"}};
    auto r = served.client().Post("/v1/renders", body.dump(), "application/json");
    return r ? r->status : -1;
  });
  for (int i = 0; i < 600 && !metric_reads(served, "pemrender_renders_in_flight 1\n"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  served.signal(SIGTERM);
  EXPECT_EQ(render.get(), 200);
  EXPECT_EQ(served.wait_exit(), 0);
  EXPECT_FALSE(served.client().Get("/healthz"));
}

TEST(ServedProcess, ARestartWithACacheDirServesKnownProbesWithoutRebuildingStacks) {
  const auto cache = fresh_folder("restart-cache");
  const nlohmann::json request{{"width", 32}, {"height", 32}, {"quality", "draft"}};
  std::string probe;
  {
    ServedProcess first({"--cache-dir", cache.string()});
    ASSERT_TRUE(first.started());
    auto uploaded = first.client().Post("/v1/probes", small_probe_exr(), "image/x-exr");
    ASSERT_EQ(uploaded->status, 201);
    probe = nlohmann::json::parse(uploaded->body)["id"];
    auto body = request;
    body["probe"] = probe;
    auto r = first.client().Post("/v1/renders", body.dump(), "application/json");
    ASSERT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("X-PEM-Cache"), "miss");
    first.signal(SIGTERM);
    ASSERT_EQ(first.wait_exit(), 0);
  }
  ServedProcess second({"--cache-dir", cache.string()});
  ASSERT_TRUE(second.started());
  EXPECT_EQ(second.client().Get("/v1/probes/" + probe)->status, 200);
  auto body = request;
  body["probe"] = probe;
  auto r = second.client().Post("/v1/renders", body.dump(), "application/json");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("X-PEM-Cache"), "hit");
  EXPECT_TRUE(metric_reads(second, "pemrender_cache_builds_total{cache=\"lighting\"} 0\n"));
  EXPECT_TRUE(metric_reads(second, "pemrender_cache_disk_hits_total{cache=\"lighting\"} 1\n"));
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait_exit(), 0);
  std::filesystem::remove_all(cache);
}

TEST(ServedProcess, ABusyPortIsAClearErrorNotACrash) {
  ServedProcess first({});
  ASSERT_TRUE(first.started());
  const std::string command = std::string(PEMRENDER_BINARY) + " serve --listen 127.0.0.1:" +
                              std::to_string(first.port()) + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 74);
}

}  // namespace
}  // namespace pem::testing
