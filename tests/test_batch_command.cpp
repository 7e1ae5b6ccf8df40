// `pemrender batch` as a process: its exit status, what it prints where stderr is not a
// terminal and with --json, the files of --scenes, its shards, and a batch killed midway.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "commands.hpp"
#include "extremes/extreme_support.hpp"
#include "image/image_io.hpp"
#include "test_inputs.hpp"

namespace {

namespace fs = std::filesystem;
using pem::testing::extremes::TempFolder;

struct Finished {
  int status = -1;  // exit status; -1 if killed
  std::string out, err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

pid_t spawn(const std::vector<std::string>& args, int out_fd, int err_fd) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    // lavapipe's teardown trips LeakSanitizer after its module is unloaded (served_process.hpp).
    ::setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
    std::vector<std::string> all{PEMRENDER_BINARY, "batch"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class BatchCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    using namespace pem::testing::extremes;
    fs::create_directories(dir() / "scenes");
    write_gltf(dir() / "scenes" / "box.gltf", {box({-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f})});
    write_gltf(dir() / "scenes" / "slab.gltf", {box({-1.0f, 0.0f, -0.2f}, {1.0f, 0.3f, 0.2f}), ground(2.0f)});
    std::ofstream(dir() / "scenes" / "notes.txt") << "not a scene";
    write_probe(dir() / "probe.exr", pem::testing::smooth_probe(64));
  }
  const fs::path& dir() const { return folder_.path(); }

  // Runs `pemrender batch args`, stdout and stderr into files (so stderr is no terminal).
  Finished run(const std::vector<std::string>& args) {
    const fs::path out = dir() / "stdout.txt", err = dir() / "stderr.txt";
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t pid = spawn(args, out_fd, err_fd);
    ::close(out_fd);
    ::close(err_fd);
    Finished r;
    r.status = wait_status(pid);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
  }

  // A manifest of small renders of `scenes` (from the folder above), one output each.
  fs::path manifest(const std::vector<std::string>& scenes, const std::string& name = "manifest.jsonl") {
    std::ofstream m(dir() / name);
    for (size_t i = 0; i < scenes.size(); ++i)
      m << R"({"width": 64, "height": 64, "lights": 8, "shadow_map_size": 128, "pem_width": 64, "probe": "probe.exr", )"
        << "\"scene\": \"scenes/" << scenes[i] << "\", \"view\": \"front\", \"output\": \"out/" << i << ".png\"}\n";
    return dir() / name;
  }

 private:
  TempFolder folder_;
};

TEST_F(BatchCommand, ABadManifestExitsTwoNamingTheLineAndField) {
  std::ofstream(dir() / "bad.jsonl") << "{\"output\": \"a.png\"}\n{\"output\": \"b.png\", \"lights\": \"many\"}\n";
  ::testing::internal::CaptureStderr();
  const int status = pem::cli::pemrender_command({"batch", (dir() / "bad.jsonl").string()});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("line 2: request.lights"), std::string::npos) << err;
}

TEST_F(BatchCommand, AMissingManifestIsABadManifest) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(pem::cli::pemrender_command({"batch", (dir() / "absent.jsonl").string()}), 2);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("absent.jsonl"), std::string::npos);
}

TEST_F(BatchCommand, WithoutAManifestOrScenesItIsAUsageErrorOfTwo) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(pem::cli::pemrender_command({"batch"}), 2);
  EXPECT_EQ(pem::cli::pemrender_command({"batch", "--scenes", dir().string()}), 2);  // without --out-dir
  EXPECT_EQ(pem::cli::pemrender_command({"batch", "--shard", "0/2", manifest({"box.gltf"}).string()}), 2);
  ::testing::internal::GetCapturedStderr();
}

TEST_F(BatchCommand, WithoutATerminalItPrintsOneLinePerItemAndASummary) {
  const Finished r = run({"--jobs", "1", manifest({"box.gltf", "missing.gltf", "slab.gltf"}).string()});
  EXPECT_EQ(r.status, 1) << r.err;
  std::vector<std::string> items;
  for (const auto& l : lines_of(r.err))
    if (l.rfind("pemrender: [", 0) == 0) items.push_back(l);
  ASSERT_EQ(items.size(), 3u) << r.err;
  EXPECT_EQ(items[0].rfind("pemrender: [1/3] done line 1 (", 0), 0u) << items[0];
  EXPECT_EQ(items[1].rfind("pemrender: [2/3] failed line 2 (", 0), 0u) << items[1];
  EXPECT_NE(items[1].find("missing.gltf"), std::string::npos) << items[1];
  EXPECT_EQ(items[2].rfind("pemrender: [3/3] done line 3 (", 0), 0u) << items[2];
  EXPECT_NE(r.err.find("pemrender: batch: 2 done, 1 failed, 0 skipped of 3 in "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Vulkan validation"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no bar without a terminal";
}

TEST_F(BatchCommand, JsonProgressIsOneObjectPerLineFromStartToSummary) {
  const Finished r = run({"--jobs", "1", "--json", manifest({"box.gltf", "missing.gltf"}).string()});
  EXPECT_EQ(r.status, 1) << r.err;
  std::vector<nlohmann::json> events;
  for (const auto& l : lines_of(r.out)) events.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(events.size(), 6u) << r.out;  // start, 2 x (started, done/failed), summary
  EXPECT_EQ(events.front()["event"], "start");
  EXPECT_EQ(events.front()["total"], 2);
  EXPECT_EQ(events[2]["event"], "done");
  EXPECT_TRUE(events[2].contains("camera"));
  EXPECT_EQ(events[4]["event"], "failed");
  EXPECT_EQ(events[4]["item"], "line 2");
  EXPECT_EQ(events[4]["error"]["code"], "not found");
  EXPECT_EQ(events.back()["event"], "summary");
  EXPECT_EQ(events.back()["done"], 1);
  EXPECT_EQ(events.back()["failed"], 1);
}

TEST_F(BatchCommand, ScenesFromViewsWriteOneFileEachNamedAfterSceneAndView) {
  const Finished r = run({"--scenes", (dir() / "scenes").string(), "--views", "front,top", "--size", "64x48", "--probe",
                     (dir() / "probe.exr").string(), "--quality", "draft", "--out-dir", (dir() / "thumbs").string()});
  EXPECT_EQ(r.status, 0) << r.err;
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir() / "thumbs")) {
    names.insert(e.path().filename().string());
    const auto image = pem::read_image(e.path());
    ASSERT_TRUE(image.ok()) << e.path();
    EXPECT_EQ(image->width, 64u);
    EXPECT_EQ(image->height, 48u);
  }
  EXPECT_EQ(names, (std::set<std::string>{"box-front.png", "box-top.png", "slab-front.png", "slab-top.png"}));
}

TEST_F(BatchCommand, ShardsTogetherRenderEveryItemOnce) {
  // Items that fail at once (their scenes are missing) still say which shard took them.
  const fs::path m = manifest({"a.gltf", "b.gltf", "c.gltf", "a.gltf", "b.gltf"});
  std::multiset<int> taken;
  for (const char* shard : {"1/2", "2/2"}) {
    const Finished r = run({"--json", "--shard", shard, m.string()});
    for (const auto& l : lines_of(r.out)) {
      const auto event = nlohmann::json::parse(l);
      if (event["event"] == "failed") taken.insert(event["index"].get<int>());
    }
  }
  EXPECT_EQ(taken, (std::multiset<int>{0, 1, 2, 3, 4}));
}

TEST_F(BatchCommand, AKilledBatchLeavesOnlyWholeOutputsAndTheNextRunFinishesIt) {
  std::vector<std::string> scenes(12, "box.gltf");
  for (size_t i = 0; i < scenes.size(); i += 2) scenes[i] = "slab.gltf";
  const fs::path m = manifest(scenes);
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const int err_fd = ::open((dir() / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const pid_t pid = spawn({"--json", m.string()}, out[1], err_fd);
  ::close(out[1]);
  ::close(err_fd);
  // Killed once the first output is written, with the rest still to come.
  FILE* events = ::fdopen(out[0], "r");
  char line[4096];
  while (std::fgets(line, sizeof line, events))
    if (nlohmann::json::parse(line)["event"] == "done") break;
  ::kill(pid, SIGKILL);
  std::fclose(events);
  EXPECT_EQ(wait_status(pid), -1);

  size_t whole = 0;
  for (const auto& e : fs::directory_iterator(dir() / "out")) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') {
      EXPECT_NE(name.find(".partial-"), std::string::npos) << name;
      continue;
    }
    EXPECT_TRUE(pem::read_image(e.path()).ok()) << name << " is not a whole image";
    ++whole;
  }
  EXPECT_GE(whole, 1u);
  EXPECT_LT(whole, scenes.size());

  const Finished resumed = run({"--resume", "--json", m.string()});
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  const auto summary = nlohmann::json::parse(lines_of(resumed.out).back());
  EXPECT_EQ(summary["skipped"].get<size_t>(), whole);
  EXPECT_EQ(summary["done"].get<size_t>(), scenes.size() - whole);
  for (const auto& e : fs::directory_iterator(dir() / "out"))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path() << " was left behind";
}

}  // namespace
