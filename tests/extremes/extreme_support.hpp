#pragma once
// What the numerical-extremes tests (tests/extremes/) share: a per-test temporary folder,
// probes and glTF scenes written there for api::render (requests name files by path),
// small render requests, and the frame checks every extreme must pass.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/geometric.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "gpu_test.hpp"
#include "test_inputs.hpp"
#include "image/image.hpp"
#include "image/image_io.hpp"
#include "probe/equirect.hpp"
#include "render_job.hpp"

namespace pem::testing::extremes {

namespace fs = std::filesystem;

// A folder of its own under ::testing::TempDir() for the running test, removed after it.
class TempFolder {
 public:
  TempFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "-" + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::path(::testing::TempDir()) / ("pem-extreme-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// GPU tests of this folder: the shared context (a validation message fails the test) and a
// temporary folder for the files a request names.
class ExtremeGpuTest : public GpuTest {
 protected:
  const fs::path& dir() const { return folder_.path(); }

 private:
  TempFolder folder_;
};

// A float32 EXR probe (it holds every float exactly: NaN, Inf, 1.6e5, 1e-30).
inline std::string write_probe(const fs::path& path, const Image& probe) {
  const Status written = write_image(path, probe, EncodeOptions{ImageFormat::Exr, false, 8});
  EXPECT_TRUE(written.ok()) << (written.ok() ? "" : written.error().message);
  return path.string();
}

// The direction of texel (x, y)'s centre (spec/conventions.md).
inline Direction texel_direction(const Image& probe, uint32_t x, uint32_t y) {
  return uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
}

// A dim sky (`sky`) with a 2 x 2-texel sun of radiance `sun` around direction `toward`.
inline Image sun_probe(uint32_t width, const Direction& toward, float sun, float sky = 0.01f) {
  Image probe = Image::make(width, width / 2, 3, sky);
  const glm::dvec2 uv = direction_to_uv(glm::normalize(toward));
  const uint32_t x = uint32_t(uv.x * width - 0.5), y = uint32_t(uv.y * (width / 2) - 0.5);
  for (uint32_t dy = 0; dy < 2; ++dy)
    for (uint32_t dx = 0; dx < 2; ++dx)
      for (int c = 0; c < 3; ++c) probe.at((x + dx) % width, y + dy)[c] = sun;
  return probe;
}

// ---- glTF scenes ----------------------------------------------------------------------

struct MeshData {
  std::string name;
  std::vector<float> positions;  // xyz per vertex
  std::vector<float> normals;    // empty: the file has no NORMAL
  std::vector<uint32_t> indices;
};


// One node per mesh in scene 0, the default (white) material, one embedded buffer. No
// min/max on the accessors, so positions reach the importer as written (NaN included).
inline std::string write_gltf(const fs::path& path, const std::vector<MeshData>& meshes) {
  using nlohmann::json;
  json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}};
  doc["scenes"] = json::array({{{"nodes", json::array()}}});
  std::vector<uint8_t> bin;
  const auto add_view = [&](const void* data, size_t bytes, int target) {
    const size_t offset = bin.size();
    const auto* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + bytes);
    while (bin.size() % 4 != 0) bin.push_back(0);
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
    return doc["bufferViews"].size() - 1;
  };
  const auto add_accessor = [&](size_t view, int component, size_t count, const char* type) {
    doc["accessors"].push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
    return doc["accessors"].size() - 1;
  };
  for (const MeshData& m : meshes) {
    const size_t vertices = m.positions.size() / 3;
    json attributes;
    attributes["POSITION"] =
        add_accessor(add_view(m.positions.data(), m.positions.size() * 4, 34962), 5126, vertices, "VEC3");
    if (!m.normals.empty())
      attributes["NORMAL"] =
          add_accessor(add_view(m.normals.data(), m.normals.size() * 4, 34962), 5126, vertices, "VEC3");
    const size_t indices =
        add_accessor(add_view(m.indices.data(), m.indices.size() * 4, 34963), 5125, m.indices.size(), "SCALAR");
    doc["meshes"].push_back(
        {{"name", m.name}, {"primitives", json::array({{{"attributes", attributes}, {"indices", indices}}})}});
    doc["nodes"].push_back({{"mesh", doc["meshes"].size() - 1}});
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size() - 1);
  }
  if (!bin.empty())
    doc["buffers"] =
        json::array({{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
  std::ofstream(path) << doc.dump();
  return path.string();
}

// Appends the quad a, b, c, d (counter-clockwise seen from the front) as two triangles.
inline void add_quad(MeshData& m, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d) {
  const uint32_t base = uint32_t(m.positions.size() / 3);
  for (const glm::vec3& p : {a, b, c, d}) m.positions.insert(m.positions.end(), {p.x, p.y, p.z});
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

// The square |x|, |z| <= half at height y, facing +Y.
inline MeshData ground(float half, float y = 0.0f, const std::string& name = "ground") {
  MeshData m{name, {}, {}, {}};
  add_quad(m, {-half, y, half}, {half, y, half}, {half, y, -half}, {-half, y, -half});
  return m;
}

// A square of half-size `half` through the origin facing the unit direction n.
inline MeshData quad_facing(const glm::vec3& n, float half, const std::string& name = "quad") {
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t1 = glm::normalize(glm::cross(helper, n)) * half, t2 = glm::cross(n, t1);
  MeshData m{name, {}, {}, {}};
  add_quad(m, -t1 - t2, t1 - t2, t1 + t2, -t1 + t2);
  return m;
}

// The closed axis-aligned box [lo, hi], faces outward.
inline MeshData box(const glm::vec3& lo, const glm::vec3& hi, const std::string& name = "box") {
  MeshData m{name, {}, {}, {}};
  const auto p = [&](int x, int y, int z) { return glm::vec3(x ? hi.x : lo.x, y ? hi.y : lo.y, z ? hi.z : lo.z); };
  add_quad(m, p(0, 1, 1), p(1, 1, 1), p(1, 1, 0), p(0, 1, 0));  // +Y
  add_quad(m, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1));  // -Y
  add_quad(m, p(1, 0, 1), p(1, 0, 0), p(1, 1, 0), p(1, 1, 1));  // +X
  add_quad(m, p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0));  // -X
  add_quad(m, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1));  // +Z
  add_quad(m, p(1, 0, 0), p(0, 0, 0), p(0, 1, 0), p(1, 1, 0));  // -Z
  return m;
}

// ---- Requests and frames ----------------------------------------------------------------

// A small, fast request: few lights, small shadow maps, Lambertian white surfaces
// (spec/conventions.md's "lambert" override; the glossiness tests set their own g).
inline api::RenderRequest small_request(const std::string& scene, const std::string& probe, const Camera& camera,
                                        uint32_t width = 32, uint32_t height = 32) {
  api::RenderRequest r;
  r.material_override = api::MaterialOverride::Lambert;
  r.scene = scene;
  r.probe = probe;
  r.camera = camera;
  r.width = width;
  r.height = height;
  r.lights = 8;
  r.shadow_map_size = 256;
  r.pem_width = 64;
  return r;
}

// Looking straight down at the origin from `height`, image top toward -Z.
inline Camera top_down(double height, double yfov_deg = 20.0) {
  return Camera{{0.0, height, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, yfov_deg};
}

inline size_t non_finite_values(const Image& frame) {
  size_t bad = 0;
  for (float v : frame.pixels) bad += !std::isfinite(v);
  return bad;
}

inline size_t covered_pixels(const Image& frame) {
  size_t covered = 0;
  for (uint32_t y = 0; y < frame.height; ++y)
    for (uint32_t x = 0; x < frame.width; ++x) covered += frame.at(x, y)[3] > 0.5f;
  return covered;
}

inline bool has_note(const api::RenderResult& result, const std::string& part) {
  for (const std::string& n : result.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

inline std::string notes_of(const api::RenderResult& result) {
  std::string all;
  for (const std::string& n : result.notes) all += "\n  " + n;
  return all;
}

}  // namespace pem::testing::extremes

// The frame of a render that must succeed: ok, of the requested size, RGBA, no NaN or Inf.
#define PEM_EXPECT_FINITE_FRAME(result, w, h)                                                                 \
  do {                                                                                                        \
    ASSERT_TRUE((result).ok()) << (result).error().message;                                                   \
    ASSERT_EQ((result)->frame.width, (w));                                                                    \
    ASSERT_EQ((result)->frame.height, (h));                                                                   \
    ASSERT_EQ((result)->frame.channels, 4u);                                                                  \
    EXPECT_EQ(::pem::testing::extremes::non_finite_values((result)->frame), 0u) << "NaN or Inf in the frame"; \
  } while (0)
