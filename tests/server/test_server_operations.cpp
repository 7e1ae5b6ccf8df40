#include <fstream>
#include <future>

#include "command_output.hpp"
#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

class ServerOperations : public ServerTest {};


TEST_F(ServerOperations, HealthzSaysAlive) {
  start();
  auto r = client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_json(r)["status"], "alive");
}

TEST_F(ServerOperations, ReadyzNamesTheDevice) {
  start();
  auto r = client().Get("/readyz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(body_json(r)["device"], gpu().info().name);
}

TEST_F(ServerOperations, MetricsPassPromtoolCheck) {
  start();
  ASSERT_EQ(client().Post("/v1/renders", nlohmann::json{{"width", 32}, {"height", 32}, {"quality", "draft"}}.dump(),
                          "application/json")->status, 200);
  ASSERT_EQ(client().Get("/v1/probes/0123")->status, 404);
  auto r = client().Get("/metrics");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  for (const char* series : {"pemrender_http_requests_total{route=\"POST /v1/renders\",status=\"200\"} 1",
                             "pemrender_render_stage_duration_seconds_count{stage=\"shading\"} 1",
                             "pemrender_queue_depth 0", "pemrender_renders_in_flight 0", "pemrender_device_info{name=",
                             "pemrender_cache_bytes{cache=\"lighting\"}", "pemrender_cache_evictions_total{cache=\"results\"}"})
    EXPECT_NE(r->body.find(series), std::string::npos) << series;
  const auto path = std::filesystem::temp_directory_path() / ("pem-metrics-" + std::to_string(::getpid()) + ".txt");
  { std::ofstream(path) << r->body; }
  const CommandResult checked = run_command("promtool check metrics < " + path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(checked.exit_code, 0) << checked.output;
}

TEST_F(ServerOperations, V1RoutesNeedATokenWhenTokensAreConfigured) {
  const auto tokens = std::filesystem::temp_directory_path() / ("pem-tokens-" + std::to_string(::getpid()));
  { std::ofstream(tokens) << "# clients\nsecret-one\nsecret-two\n"; }
  server::ServiceOptions options;
  options.token_file = tokens;
  start(options);
  auto without = client().Get("/v1/probes/default");
  ASSERT_TRUE(without);
  EXPECT_EQ(without->status, 401);
  EXPECT_EQ(without->get_header_value("WWW-Authenticate"), "Bearer");
  auto wrong = client().Get("/v1/probes/default", {{"Authorization", "Bearer secret-on"}});
  EXPECT_EQ(wrong->status, 401);
  auto right = client().Get("/v1/probes/default", {{"Authorization", "Bearer secret-two"}});
  EXPECT_EQ(right->status, 200);
  EXPECT_EQ(client().Get("/healthz")->status, 200);
  EXPECT_EQ(client().Get("/readyz")->status, 200);
  std::filesystem::remove(tokens);
}

TEST_F(ServerOperations, AFloodAgainstAQueueOfOneGets429sAndNo5xx) {
  server::ServiceOptions options;
  options.queue_length = 1;
  options.concurrent_renders = 1;
  start(options);
  std::vector<std::future<int>> statuses;
  for (int i = 0; i < 12; ++i)
    statuses.push_back(std::async(std::launch::async, [this, i] {
      // Distinct sizes, so no two share a cached result.
      const nlohmann::json body{{"width", 64 + i}, {"height", 64}, {"quality", "draft"}};
      auto r = client().Post("/v1/renders", body.dump(), "application/json");
      if (!r) return -1;
      if (r->status == 429) {
        EXPECT_EQ(r->get_header_value("Retry-After"), "1");
      }
      return r->status;
    }));
  int ok = 0, refused = 0;
  for (auto& s : statuses) {
    const int status = s.get();
    EXPECT_TRUE(status == 200 || status == 429) << status;
    ok += status == 200;
    refused += status == 429;
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(refused, 1);
  EXPECT_NE(client().Get("/metrics")->body.find("pemrender_refusals_total{reason=\"queue_full\"}"), std::string::npos);
}

TEST_F(ServerOperations, ARenderThatCannotStartBeforeItsDeadlineIs503) {
  server::ServiceOptions options;
  options.queue_length = 8;
  options.concurrent_renders = 1;
  options.deadline = std::chrono::milliseconds(1);
  start(options);
  std::vector<std::future<int>> statuses;
  for (int i = 0; i < 4; ++i)
    statuses.push_back(std::async(std::launch::async, [this, i] {
      const nlohmann::json body{{"width", 128 + i}, {"height", 128}, {"quality", "draft"}};
      auto r = client().Post("/v1/renders", body.dump(), "application/json");
      return r ? r->status : -1;
    }));
  int late = 0;
  for (auto& s : statuses) {
    const int status = s.get();
    EXPECT_TRUE(status == 200 || status == 503) << status;
    late += status == 503;
  }
  EXPECT_GE(late, 1);
}

}  // namespace
}  // namespace pem::testing
