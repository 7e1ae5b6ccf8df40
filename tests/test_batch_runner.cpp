// Batches through one session: failures reported and passed over, each scene loaded and
// each probe's stacks built once, outputs written whole and skipped when up to date.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "batch_manifest.hpp"
#include "batch_output.hpp"
#include "batch_plan.hpp"
#include "batch_runner.hpp"
#include "extremes/extreme_support.hpp"
#include "image/image_io.hpp"
#include "render_session.hpp"
#include "status_map.hpp"
#include "test_inputs.hpp"

namespace {

namespace fs = std::filesystem;
using pem::api::BatchEvent;
using pem::api::BatchEventKind;
using pem::testing::extremes::ExtremeGpuTest;

// Small and quick: 64² frames, 8 lights, 128² shadow maps, 64-wide stacks.
constexpr const char* kSmall = R"("width": 64, "height": 64, "lights": 8, "shadow_map_size": 128, "pem_width": 64)";

class BatchTest : public ExtremeGpuTest {
 protected:
  void SetUp() override {
    ExtremeGpuTest::SetUp();
    using namespace pem::testing::extremes;
    write_gltf(dir() / "box.gltf", {box({-0.5f, 0.0f, -0.5f}, {0.5f, 1.0f, 0.5f})});
    write_gltf(dir() / "slab.gltf", {box({-1.0f, 0.0f, -0.2f}, {1.0f, 0.3f, 0.2f}), ground(2.0f)});
    write_probe(dir() / "probe.exr", pem::testing::smooth_probe(64));
  }

  std::vector<pem::api::BatchItem> items(const std::string& manifest) {
    auto parsed = pem::api::parse_batch_manifest(manifest, dir());
    EXPECT_TRUE(parsed.ok()) << parsed.error().message;
    return parsed.ok() ? pem::api::plan_batch(*parsed) : std::vector<pem::api::BatchItem>{};
  }

  // A line of the manifest: the small request under `probe` with these fields more.
  static std::string line(const std::string& fields, const std::string& probe = "probe.exr") {
    return std::string("{") + kSmall + ", \"probe\": \"" + probe + "\", " + fields + "}\n";
  }

  std::unique_ptr<pem::api::RenderSession> session() {
    pem::api::SessionOptions options;
    options.every_pem_level = true;
    auto s = pem::api::RenderSession::create(gpu(), options);
    EXPECT_TRUE(s.ok());
    return std::move(*s);
  }

  pem::api::BatchCounts run(pem::api::RenderSession& s, const std::vector<pem::api::BatchItem>& batch,
                            pem::api::BatchOptions options = {}) {
    events_.clear();
    return pem::api::run_batch(s, batch, options, [&](const BatchEvent& e) {
      for (const auto& m : e.validation) ADD_FAILURE() << "validation: " << m.text;
      events_.push_back({e.kind, e.item->label, e.error ? e.error->message : ""});
    });
  }

  struct Seen {
    BatchEventKind kind;
    std::string label, error;
  };
  std::vector<Seen> events_;

  std::vector<std::string> labels(BatchEventKind kind) const {
    std::vector<std::string> out;
    for (const auto& e : events_)
      if (e.kind == kind) out.push_back(e.label);
    return out;
  }
  std::string error_of(const std::string& label) const {
    for (const auto& e : events_)
      if (e.kind == BatchEventKind::Failed && e.label == label) return e.error;
    return "";
  }
};

TEST_F(BatchTest, BadItemsAreReportedWithTheirReasonAndTheGoodOnesWritten) {
  std::ofstream(dir() / "corrupt.glb") << "not a glTF file";
  // A header claiming more texels than any probe may have: refused before any is read.
  std::ofstream(dir() / "huge.hdr") << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 65536 +X 131072\n";
  const auto batch = items(line(R"("scene": "box.gltf", "view": "front", "output": "good-1.png")") +
                           line(R"("scene": "missing.glb", "output": "missing.png")") +
                           line(R"("scene": "corrupt.glb", "output": "corrupt.png")") +
                           line(R"("scene": "box.gltf", "output": "huge.png")", "huge.hdr") +
                           line(R"("scene": "slab.gltf", "view": "top", "output": "good-2.png")"));
  auto s = session();
  const auto counts = run(*s, batch);
  EXPECT_EQ(counts.total, 5u);
  EXPECT_EQ(counts.done, 2u);
  EXPECT_EQ(counts.failed, 3u);
  EXPECT_EQ(pem::api::batch_exit_code(counts), 1);
  // In the plan's order: by probe, then scene.
  EXPECT_EQ(labels(BatchEventKind::Failed), (std::vector<std::string>{"line 4", "line 3", "line 2"}));
  EXPECT_NE(error_of("line 2").find("missing.glb"), std::string::npos) << error_of("line 2");
  EXPECT_NE(error_of("line 3").find("corrupt.glb"), std::string::npos) << error_of("line 3");
  EXPECT_NE(error_of("line 4").find("limit"), std::string::npos) << error_of("line 4");
  for (const char* name : {"good-1.png", "good-2.png"}) {
    const auto image = pem::read_image(dir() / name);
    ASSERT_TRUE(image.ok()) << name;
    EXPECT_EQ(image->width, 64u);
  }
  for (const char* name : {"missing.png", "corrupt.png", "huge.png"}) EXPECT_FALSE(fs::exists(dir() / name)) << name;
}

TEST_F(BatchTest, EachSceneIsLoadedOnceAndTheProbesStacksBuiltOnceAcrossTheBatch) {
  std::string manifest;
  for (const char* scene : {"box.gltf", "slab.gltf"})
    for (const char* view : {"front", "right", "three-quarter"})
      manifest += line(std::string("\"scene\": \"") + scene + "\", \"view\": \"" + view + "\", \"output\": \"" + scene +
                       "-" + view + ".png\"");
  auto s = session();
  // Two at a time: the second worker waits for a load in flight rather than repeating it.
  const auto counts = run(*s, items(manifest), {2, false});
  EXPECT_EQ(counts.done, 6u);
  const auto stats = s->stats();
  EXPECT_EQ(stats.scenes.builds, 2u);
  EXPECT_EQ(stats.probes.builds, 1u);
  EXPECT_EQ(stats.lighting.builds, 1u);
  // A scene's views share shadow maps wherever the same lights reach its visible surfaces.
  EXPECT_LT(stats.shadows.builds, 6u);
}

TEST_F(BatchTest, AnOutputStoresTheHashOfItsRequest) {
  const auto batch = items(line(R"("view": "front", "output": "a.png")"));
  auto s = session();
  ASSERT_EQ(run(*s, batch).done, 1u);
  const auto stored = pem::read_image_text(dir() / "a.png", pem::api::kRequestHashText);
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ(**stored, batch[0].request_hash);
}

TEST_F(BatchTest, ResumeSkipsUpToDateOutputsAndRedoesStaleOnes) {
  const std::string scene = R"("scene": "box.gltf", "view": "front", )";
  const auto first = items(line(scene + R"("output": "a.png")") + line(scene + R"("output": "b.png")") +
                           line(scene + R"("output": "c.exr")"));
  auto s = session();
  ASSERT_EQ(run(*s, first).done, 3u);
  // b.png older than its probe; c.exr asked for with other output options.
  const auto probe_time = fs::last_write_time(dir() / "probe.exr");
  fs::last_write_time(dir() / "b.png", probe_time - std::chrono::seconds(10));
  const auto second = items(line(scene + R"("output": "a.png")") + line(scene + R"("output": "b.png")") +
                            line(scene + R"("output": {"path": "c.exr", "half": true})"));
  const auto counts = run(*s, second, {1, true});
  EXPECT_EQ(counts.skipped, 1u);
  EXPECT_EQ(counts.done, 2u);
  EXPECT_EQ(labels(BatchEventKind::Skipped), (std::vector<std::string>{"line 1"}));
  EXPECT_EQ(labels(BatchEventKind::Done), (std::vector<std::string>{"line 2", "line 3"}));
  // Without --resume everything is rendered again.
  EXPECT_EQ(run(*s, second).done, 3u);
}

TEST_F(BatchTest, APartialFileOfAKilledRunIsNeitherTakenForItsOutputNorKept) {
  const auto batch = items(line(R"("view": "front", "output": "a.png")"));
  std::ofstream(dir() / ".a.png.partial-99999-0") << "half a PNG";
  std::ofstream(dir() / ".other.png.partial-99999-0") << "another batch's";
  auto s = session();
  EXPECT_EQ(run(*s, batch, {1, true}).done, 1u);
  EXPECT_TRUE(pem::read_image(dir() / "a.png").ok());
  EXPECT_FALSE(fs::exists(dir() / ".a.png.partial-99999-0"));
  EXPECT_TRUE(fs::exists(dir() / ".other.png.partial-99999-0"));
}

TEST(BatchOutput, AnAtomicWriteLeavesOnlyTheWholeFile) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pem-batch-write-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::vector<uint8_t> bytes(100000, 7);
  ASSERT_TRUE(pem::api::write_output_atomically(dir / "sub" / "a.png", bytes).ok());
  EXPECT_EQ(fs::file_size(dir / "sub" / "a.png"), bytes.size());
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "sub")) ++files;
  EXPECT_EQ(files, 1u);
  fs::remove_all(dir);
}

}  // namespace
