// Faults a process meets (docs/reliability.md, "Faults"): a device lost or a fence timed out
// mid-render, SIGKILL mid-render and mid disk-cache write, a full disk under the cache.
// Lavapipe never loses its device and the disk here is never full, so the device faults and
// the ENOSPC fallback are injected (PEM_FAULT_INJECT, core/fault_injection.hpp).
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/mount.h>

#include "served_process.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The built-in scene and probe, small: the default probe's stacks are built on the first
// render, so every fault below meets a cold cache.
const nlohmann::json kRender{{"width", 48}, {"height", 32}, {"quality", "draft"}};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

httplib::Result render(const ServedProcess& p, const nlohmann::json& body) {
  return p.client().Post("/v1/renders", body.dump(), "application/json");
}

std::string upload_probe(const ServedProcess& p, const std::string& bytes) {
  auto r = p.client().Post("/v1/probes", bytes, "image/x-exr");
  return r && (r->status == 201 || r->status == 200) ? nlohmann::json::parse(r->body)["id"].get<std::string>() : "";
}

// What a service that met no fault answers: the image every recovery must match. On a
// thread of its own, so that it starts while the test's own service does.
std::future<std::string> fresh_render(const nlohmann::json& body, const std::string& probe = {}) {
  return std::async(std::launch::async, [body, probe] {
    ServedProcess fresh({});
    if (!fresh.started() || (!probe.empty() && upload_probe(fresh, probe).empty())) return std::string("no service");
    auto r = render(fresh, body);
    return r && r->status == 200 ? r->body : std::string("no render");
  });
}

// Files in `dir` whose names contain `part`.
size_t files_with(const fs::path& dir, const std::string& part) {
  size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) n += has(e.path().filename().string(), part);
  return n;
}

// The service's log must show the events and no validation message.
void expect_clean_log(const std::string& log, const std::vector<std::string>& events) {
  for (const auto& e : events) EXPECT_TRUE(has(log, "\"event\":\"" + e + "\"")) << e << " not in\n" << log;
  EXPECT_FALSE(has(log, "alidation")) << log;
}

// The faulted render answers 503 naming the fault; the next one, on a reopened device, is the
// fresh service's image, from the stacks built before the fault.
void expect_recovery_from(const std::string& fault, const std::string& named) {
  auto expected = fresh_render(kRender);
  const fs::path log = fresh_folder("fault-log");
  ServedProcess served({}, {"PEM_FAULT_INJECT=" + fault}, log);
  ASSERT_TRUE(served.started());
  auto failed = render(served, kRender);
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->status, 503);
  EXPECT_TRUE(has(nlohmann::json::parse(failed->body).value("detail", ""), named)) << failed->body;
  EXPECT_EQ(failed->get_header_value("Retry-After"), "1");
  auto next = render(served, kRender);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status, 200) << next->body;
  EXPECT_TRUE(next->body == expected.get()) << "the render after the recovery differs from a fresh service's";
  EXPECT_EQ(next->get_header_value("X-PEM-Cache"), "hit");
  EXPECT_TRUE(metric_reads(served, "pemrender_device_recreations_total 1\n"));
  EXPECT_GT(served.wait_ready(Clock::now()), 0.0);
  const auto status = nlohmann::json::parse(served.client().Get("/v1/status")->body);
  EXPECT_EQ(status["device"]["recreations"], 1);
  EXPECT_EQ(status["device"]["unavailable"], "");
  served.signal(SIGTERM);
  EXPECT_EQ(served.wait_exit(), 0);
  expect_clean_log(read_text(log), {"device_lost", "device_recreated"});
  fs::remove(log);
}

// The 12th submission falls in the frame passes of the first render, after the default
// probe's PEM build (9 submissions at draft): the next render must find those stacks kept.
TEST(ServedFaults, ALostDeviceFailsThatRenderWith503AndTheNextRendersOnAFreshDevice) {
  expect_recovery_from("device_lost:12", "the device was lost during the render (GPU submission failed: "
                                        "VK_ERROR_DEVICE_LOST");
}

TEST(ServedFaults, AFenceTimeoutFailsThatRenderWith503AndTheNextRendersOnAFreshDevice) {
  expect_recovery_from("fence_timeout:12", "the render timed out on the device (GPU work did not finish within");
}

// The first service dies with a render in flight; a second on the same folder is ready within
// seconds, knows the uploaded probe and renders what a fresh service renders.
TEST(ServedFaults, ARestartAfterASigkillMidRenderIsReadyWithinSecondsAndRendersAsAFreshServiceDoes) {
  const fs::path cache = fresh_folder("kill-render");
  const std::string probe_bytes = small_probe_exr(0.3f);
  nlohmann::json body{{"width", 96}, {"height", 64}, {"quality", "draft"}};
  std::future<std::string> expected;
  {
    ServedProcess first({"--cache-dir", cache.string()});
    ASSERT_TRUE(first.started());
    body["probe"] = upload_probe(first, probe_bytes);
    expected = fresh_render(body, probe_bytes);
    auto in_flight = std::async(std::launch::async, [&] { return render(first, body).error(); });
    for (int i = 0; i < 1000 && !metric_reads(first, "pemrender_renders_in_flight 1\n"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    first.signal(SIGKILL);
    EXPECT_EQ(first.wait_exit(), -1);
    in_flight.wait();
  }
  expected.wait();  // not to share the machine with the restart it times
  const auto start = Clock::now();
  const fs::path log = fresh_folder("kill-render-log");
  ServedProcess second({"--cache-dir", cache.string()}, {}, log);
  ASSERT_TRUE(second.started());
  const double ready_s = second.wait_ready(start);
  std::printf("ready %.2f s after the restart following a SIGKILL mid-render\n", ready_s);
  RecordProperty("ready_ms", int(ready_s * 1000));
  EXPECT_GT(ready_s, 0.0);
  EXPECT_LT(ready_s, 10.0);
  EXPECT_EQ(second.client().Get("/v1/probes/" + body["probe"].get<std::string>())->status, 200);
  auto r = render(second, body);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(r->body == expected.get()) << "the restarted service's render differs from a fresh service's";
  EXPECT_EQ(files_with(cache / "lighting", ".tmp."), 0u);
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait_exit(), 0);
  expect_clean_log(read_text(log), {"listening"});
  fs::remove_all(cache);
  fs::remove(log);
}

// A kill half way through writing a PEM stack leaves a partial file beside the entries and no
// entry: the restart removes the partial file, builds the stacks again and stores them whole.
TEST(ServedFaults, ASigkillMidCacheWriteLeavesAPartialFileTheRestartRemovesAndNeverReads) {
  const fs::path cache = fresh_folder("kill-write");
  {
    ServedProcess first({"--cache-dir", cache.string()}, {"PEM_FAULT_INJECT=cache_write_kill:1"});
    ASSERT_TRUE(first.started());
    EXPECT_FALSE(render(first, kRender));  // killed before it could answer
    EXPECT_EQ(first.wait_exit(), -1);
    EXPECT_EQ(files_with(cache / "lighting", ".pemc.tmp." + std::to_string(first.pid()) + "."), 1u);
    EXPECT_EQ(files_with(cache / "lighting", ".pemc") - files_with(cache / "lighting", ".tmp."), 0u);
  }
  const auto start = Clock::now();
  const fs::path log = fresh_folder("kill-write-log");
  ServedProcess second({"--cache-dir", cache.string()}, {}, log);
  ASSERT_TRUE(second.started());
  const double ready_s = second.wait_ready(start);
  std::printf("ready %.2f s after the restart following a SIGKILL mid cache write\n", ready_s);
  RecordProperty("ready_ms", int(ready_s * 1000));
  EXPECT_GT(ready_s, 0.0);
  EXPECT_LT(ready_s, 10.0);
  EXPECT_EQ(files_with(cache / "lighting", ".tmp."), 0u);
  auto r = render(second, kRender);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("X-PEM-Cache"), "miss");
  EXPECT_TRUE(has(second.client().Get("/readyz")->body, "\"writes\":1"));
  EXPECT_EQ(files_with(cache / "lighting", ".pemc"), 1u);
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait_exit(), 0);
  const std::string text = read_text(log);
  EXPECT_TRUE(has(text, "removed 1 partial file(s) left by writers that were stopped mid-write")) << text;
  expect_clean_log(text, {"cache"});
  fs::remove_all(cache);
  fs::remove(log);
}

// What a power cut or a bad disk can leave under an entry's own name: one entry truncated,
// another with a flipped byte. Neither is used: each is removed, counted, logged and rebuilt,
// and the renders are the first service's.
TEST(ServedFaults, TruncatedAndCorruptCacheEntriesAreRemovedCountedAndRebuiltNeverUsed) {
  const fs::path cache = fresh_folder("bad-entries");
  const std::string probes[] = {small_probe_exr(0.2f), small_probe_exr(0.6f)};
  nlohmann::json bodies[2];
  std::string images[2];
  {
    ServedProcess first({"--cache-dir", cache.string()});
    ASSERT_TRUE(first.started());
    for (int i = 0; i < 2; ++i) {
      bodies[i] = kRender;
      bodies[i]["probe"] = upload_probe(first, probes[i]);
      auto r = render(first, bodies[i]);
      ASSERT_TRUE(r && r->status == 200);
      images[i] = r->body;
    }
    first.signal(SIGTERM);
    ASSERT_EQ(first.wait_exit(), 0);
  }
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache / "lighting")) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 2u);
  fs::resize_file(entries[0], fs::file_size(entries[0]) / 2);
  {
    std::fstream f(entries[1], std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-1, std::ios::end);
    const char last = char(f.get());
    f.seekp(-1, std::ios::end);
    f.put(char(last ^ 0x40));
  }
  const fs::path log = fresh_folder("bad-entries-log");
  ServedProcess second({"--cache-dir", cache.string()}, {}, log);
  ASSERT_TRUE(second.started());
  for (int i = 0; i < 2; ++i) {
    auto r = render(second, bodies[i]);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("X-PEM-Cache"), "miss");
    EXPECT_TRUE(r->body == images[i]) << "probe " << i << ": the render differs from the first service's";
  }
  EXPECT_TRUE(metric_reads(second, "pemrender_cache_disk_rejects_total{cache=\"lighting\"} 2\n"));
  EXPECT_TRUE(has(second.client().Get("/readyz")->body, "\"rejects\":2"));
  second.signal(SIGTERM);
  EXPECT_EQ(second.wait_exit(), 0);
  const std::string text = read_text(log);
  EXPECT_TRUE(has(text, "(truncated, or written for another key)")) << text;
  EXPECT_TRUE(has(text, "checksum mismatch")) << text;
  expect_clean_log(text, {"cache"});
  fs::remove_all(cache);
  fs::remove(log);
}

// Renders go on while every cache write fails: the image is a fresh service's, and the failure
// is counted, logged and said by /readyz, which stays ready.
void expect_renders_despite_failing_writes(const fs::path& cache, const std::vector<std::string>& environment,
                                           const std::function<void()>& fill_disk, const std::string& error) {
  auto expected = fresh_render(kRender);
  const fs::path log = fresh_folder("full-disk-log");
  ServedProcess served({"--cache-dir", cache.string()}, environment, log);
  ASSERT_TRUE(served.started());
  fill_disk();
  auto r = render(served, kRender);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_TRUE(r->body == expected.get()) << "the render differs from a fresh service's";
  EXPECT_TRUE(metric_reads(served, "pemrender_cache_disk_write_failures_total{cache=\"lighting\"} 1\n"));
  auto ready = served.client().Get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  const auto disk = nlohmann::json::parse(ready->body)["disk_cache"];
  EXPECT_EQ(disk.value("write_failures", 0), 1) << ready->body;
  EXPECT_TRUE(has(disk.value("last_error", ""), error)) << ready->body;
  EXPECT_EQ(files_with(cache / "lighting", ".pemc"), 0u);
  served.signal(SIGTERM);
  EXPECT_EQ(served.wait_exit(), 0);
  const std::string text = read_text(log);
  EXPECT_TRUE(has(text, "disk cache write failed, served without it")) << text;
  expect_clean_log(text, {"cache"});
  fs::remove(log);
}

TEST(ServedFaults, AFullDiskUnderTheCacheLeavesRendersCorrectAndIsReported) {
  const fs::path cache = fresh_folder("full-disk");
  fs::create_directories(cache);
  if (::mount("tmpfs", cache.c_str(), "tmpfs", 0, "size=256k") != 0) {
    const std::string why = std::strerror(errno);
    fs::remove_all(cache);
    GTEST_SKIP() << "cannot mount a 256 KiB tmpfs for the cache (" << why
                 << "; needs root or CAP_SYS_ADMIN): ACacheWriteFailingWithEnospc... covers the same path";
  }
  // Filled once the service has made its folders, so that only the cache's writes fail.
  const auto fill = [&] {
    std::ofstream filler(cache / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), std::streamsize(block.size())) && filler.flush()) {
    }
  };
  expect_renders_despite_failing_writes(cache, {}, fill, "No space left on device");
  ::umount2(cache.c_str(), MNT_DETACH);
  fs::remove_all(cache);
}

TEST(ServedFaults, ACacheWriteFailingWithEnospcLeavesRendersCorrectAndIsReported) {
  const fs::path cache = fresh_folder("enospc");
  expect_renders_despite_failing_writes(cache, {"PEM_FAULT_INJECT=cache_write_enospc:1"}, [] {},
                                        "No space left on device");
  fs::remove_all(cache);
}

}  // namespace
}  // namespace pem::testing
