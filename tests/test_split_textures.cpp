// A scene's texels are spread over four storage buffers of as many texels as the device's
// storage range holds, one texture straddling two where it falls across a boundary, and a
// frame is the same as with them all in one buffer. A context with a capped range splits
// small textures the way a large scene's are split on lavapipe (128 MiB); a texture past
// lavapipe's range renders its texels there. Vertex and index buffers are no storage
// buffers, so a mesh past the range is drawn too.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/lit_shading_pass.hpp"
#include "frame/shadow_pass.hpp"
#include "gpu_test.hpp"
#include "lighting/probe_lighting.hpp"
#include "render_job.hpp"
#include "test_inputs.hpp"

namespace {

using pem::testing::CappedGpuTest;
using pem::testing::GpuTest;

// 1 MiB: 262144 texels a buffer, 4 MiB of textures in all.
constexpr VkDeviceSize kCappedRange = VkDeviceSize(1) << 20;
constexpr uint64_t kTexelsPerBuffer = kCappedRange / 4;

pem::Texture random_texture(uint32_t width, uint32_t height, uint32_t seed, bool srgb) {
  std::mt19937 rng(seed);
  pem::Texture t{width, height, std::vector<uint8_t>(size_t(width) * height * 4), srgb, pem::Sampler{}};
  for (uint8_t& b : t.rgba8) b = uint8_t(rng() >> 24);
  return t;
}

pem::TextureRef ref(int32_t texture) {
  pem::TextureRef r;
  r.texture = texture;
  return r;
}

// A square facing the camera, UV (0, 0) at its top left, whose four textures of random
// texels lie across every buffer boundary: the emission texels [0, 65536), the base colour's
// [65536, 415536) over 262144, the metallic-roughness [415536, 775536) over 524288 and the
// normal map's [775536, 895536) over 786432. The base colour's alpha is cut at 0.5.
pem::Scene textured_square() {
  pem::Scene s;
  s.positions = {{-1, 1, 0}, {1, 1, 0}, {1, -1, 0}, {-1, -1, 0}};
  s.normals.assign(4, {0, 0, 1});
  s.colors.assign(4, glm::vec4(1));
  s.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  s.uv1 = s.uv0;
  s.tangents.assign(4, {1, 0, 0, 1});
  s.indices = {0, 3, 2, 0, 2, 1};
  s.textures = {random_texture(256, 256, 1, true), random_texture(500, 700, 2, true),
                random_texture(600, 600, 3, false), random_texture(400, 300, 4, false)};
  pem::Material m;
  m.emissive_factor = {0.5f, 0.5f, 0.5f};
  m.emissive_texture = ref(0);
  m.base_color_texture = ref(1);
  m.metallic_roughness_texture = ref(2);
  m.normal_texture = ref(3);
  m.alpha_mode = pem::AlphaMode::Mask;
  m.alpha_cutoff = 0.5f;
  s.materials = {m};
  s.primitives = {{0, 6, 0}};
  s.bounds = pem::triangle_bounds(s);
  return s;
}

// Straight at the square, which fills the 64 x 64 frame.
pem::CameraBasis facing_camera() {
  return *pem::make_camera_basis({{0, 0, 1.7320508}, {0, 0, 0}, {0, 1, 0}, 60}, 64, 64);
}

// Values whose bits differ: 0 when the two are bit-identical.
size_t differing_bits(std::span<const float> a, std::span<const float> b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i]);
  return n;
}

// The six G-buffer images, one after another, with the metallic-roughness inputs.
std::vector<float> gbuffer_values(pem::gpu::Context& ctx, const pem::Scene& scene) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  auto g = pass->render(*mesh, facing_camera(), pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(g.ok()) << g.error().message;
  std::vector<float> values;
  for (const auto& target : g->targets.colors) {
    auto image = pem::download_target(target);
    values.insert(values.end(), image->pixels.begin(), image->pixels.end());
  }
  return values;
}

const std::vector<glm::dvec3> kTowardLights = {{0.3, 0.4, 1.0}, {-0.6, 0.2, 0.7}};

// Every depth of one alpha-cut 256² shadow map per light.
std::vector<float> shadow_depths(pem::gpu::Context& ctx, const pem::Scene& scene) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto maps = pem::render_shadow_maps(ctx, *mesh, kTowardLights, 256, pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  std::vector<float> depths;
  for (const auto& buffer : maps->depths) {
    auto d = buffer.download_as<float>(buffer.size() / sizeof(float));
    depths.insert(depths.end(), d->begin(), d->end());
  }
  return depths;
}

// The whole path with the metallic-roughness inputs: G-buffer, lights, shadow maps, shading.
pem::Image lit_frame(pem::gpu::Context& ctx, const pem::Scene& scene) {
  auto mesh = pem::upload_mesh(ctx, scene);
  EXPECT_TRUE(mesh.ok()) << mesh.error().message;
  auto pass = pem::GBufferPass::create(ctx);
  const pem::CameraBasis basis = facing_camera();
  auto gbuffer = pass->render(*mesh, basis, pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(gbuffer.ok()) << gbuffer.error().message;
  const pem::Image probe = pem::testing::smooth_probe(64);
  pem::ProbeLightingParams params;
  params.lights = 4;
  params.pem.base_width = 32;
  auto lighting = pem::build_probe_lighting(ctx, probe, params);
  EXPECT_TRUE(lighting.ok()) << lighting.error().message;
  std::vector<glm::dvec3> toward;
  for (const auto& l : lighting->lights.lights) toward.push_back(l.direction);
  auto maps = pem::render_shadow_maps(ctx, *mesh, toward, 128, pem::SurfaceInputs::MetallicRoughness);
  EXPECT_TRUE(maps.ok()) << maps.error().message;
  pem::ShadingOptions shading;
  shading.inputs = pem::SurfaceInputs::MetallicRoughness;
  auto frame = pem::shade_lit(ctx, *gbuffer, basis, probe, *lighting, *maps, shading);
  EXPECT_TRUE(frame.ok()) << frame.error().message;
  return frame.ok() ? std::move(*frame) : pem::Image{};
}

class SplitTexturesTest : public CappedGpuTest {
 protected:
  static void SetUpTestSuite() { open_capped(kCappedRange); }
};

TEST_F(SplitTexturesTest, TexturesPastTheStorageRangeFillFourBuffersTextureAfterTexture) {
  const pem::Scene scene = textured_square();
  auto mesh = pem::upload_mesh(capped(), scene);
  ASSERT_TRUE(mesh.ok()) << mesh.error().message;
  EXPECT_EQ(mesh->texels_per_buffer, kTexelsPerBuffer);
  std::vector<uint8_t> all;
  for (const pem::Texture& t : scene.textures) all.insert(all.end(), t.rgba8.begin(), t.rgba8.end());
  ASSERT_EQ(all.size(), 895536u * 4);
  for (uint32_t b = 0; b < pem::kTexelBufferCount; ++b) {
    const size_t first = b * kTexelsPerBuffer * 4, bytes = std::min<size_t>(all.size() - first, kCappedRange);
    ASSERT_EQ(mesh->texels[b].size(), bytes) << "buffer " << b;
    auto held = mesh->texels[b].download_as<uint8_t>(bytes);
    ASSERT_TRUE(held.ok());
    EXPECT_TRUE(std::equal(held->begin(), held->end(), all.begin() + ptrdiff_t(first))) << "buffer " << b;
  }
}

TEST_F(SplitTexturesTest, TheGBufferIsBitIdenticalFromSplitTextures) {
  const pem::Scene scene = textured_square();
  const std::vector<float> whole = gbuffer_values(gpu(), scene), split = gbuffer_values(capped(), scene);
  ASSERT_EQ(whole.size(), 6u * 64 * 64 * 4);
  EXPECT_EQ(differing_bits(split, whole), 0u);
}

TEST_F(SplitTexturesTest, AlphaCutShadowMapsAreBitIdenticalFromSplitTextures) {
  const pem::Scene scene = textured_square();
  const std::vector<float> whole = shadow_depths(gpu(), scene), split = shadow_depths(capped(), scene);
  ASSERT_EQ(whole.size(), 2u * 256 * 256);
  EXPECT_EQ(differing_bits(split, whole), 0u);
}

TEST_F(SplitTexturesTest, TheLitFrameIsBitIdenticalFromSplitTextures) {
  const pem::Scene scene = textured_square();
  const pem::Image whole = lit_frame(gpu(), scene), split = lit_frame(capped(), scene);
  ASSERT_EQ(whole.pixels.size(), 64u * 64 * 4);
  EXPECT_EQ(differing_bits(split.pixels, whole.pixels), 0u);
}

TEST_F(SplitTexturesTest, TexturesFourBuffersCannotHoldAreRefusedNamingTheirBytes) {
  pem::Scene scene = textured_square();
  scene.textures.push_back(random_texture(400, 400, 5, false));  // 1055536 texels, past 1048576
  auto mesh = pem::upload_mesh(capped(), scene);
  ASSERT_FALSE(mesh.ok());
  EXPECT_EQ(mesh.error().code, pem::ErrorCode::LimitExceeded);
  EXPECT_NE(mesh.error().message.find("4222144 bytes"), std::string::npos) << mesh.error().message;
  EXPECT_NE(mesh.error().message.find("4194304 bytes"), std::string::npos) << mesh.error().message;
}

// A 320 x 320 grid of vertices over the square: 1.2 MB of positions and 2.4 MB of indices.
pem::Scene fine_grid() {
  constexpr uint32_t n = 320;
  pem::Scene s;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const float u = float(x) / (n - 1), v = float(y) / (n - 1);
      s.positions.push_back({2 * u - 1, 1 - 2 * v, 0.1f * std::sin(20 * u) * std::cos(15 * v)});
      s.normals.push_back({0, 0, 1});
      s.uv0.push_back({u, v});
    }
  s.colors.assign(s.positions.size(), glm::vec4(1));
  s.uv1 = s.uv0;
  s.tangents.assign(s.positions.size(), {1, 0, 0, 1});
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const uint32_t i = y * n + x;
      s.indices.insert(s.indices.end(), {i, i + n, i + n + 1, i, i + n + 1, i + 1});
    }
  s.textures = {random_texture(64, 64, 6, true)};
  s.materials.resize(1);
  s.materials[0].base_color_texture = ref(0);
  s.primitives = {{0, uint32_t(s.indices.size()), 0}};
  s.bounds = pem::triangle_bounds(s);
  return s;
}

TEST_F(SplitTexturesTest, AMeshPastTheStorageRangeIsDrawnAsWithoutTheCap) {
  const pem::Scene scene = fine_grid();
  ASSERT_GT(scene.indices.size() * sizeof(uint32_t), kCappedRange);
  ASSERT_GT(scene.positions.size() * sizeof(glm::vec3), kCappedRange);
  const std::vector<float> whole = gbuffer_values(gpu(), scene), split = gbuffer_values(capped(), scene);
  ASSERT_EQ(whole.size(), 6u * 64 * 64 * 4);
  EXPECT_EQ(differing_bits(split, whole), 0u);
}

namespace fs = std::filesystem;
using nlohmann::json;

// 8192 x 4352 RGBA8 is 136 MiB, past lavapipe's range of 128 MiB: rows 0-4095 fill the first
// buffer there, rows 4096-4351 the second. Each quarter of the texture has its colour.
constexpr uint32_t kWide = 8192, kTall = 4352, kSplitRow = 4096;

std::array<uint8_t, 3> quarter_colour(uint32_t x, uint32_t y) {
  if (y < kSplitRow) return x < kWide / 2 ? std::array<uint8_t, 3>{255, 0, 0} : std::array<uint8_t, 3>{0, 255, 0};
  return x < kWide / 2 ? std::array<uint8_t, 3>{0, 0, 255} : std::array<uint8_t, 3>{255, 255, 0};
}

// The texture as an RGB PNG, a row at a time; solid quarters compress to little.
std::vector<uint8_t> quarters_png() {
  std::vector<uint8_t> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("png");
  EXPECT_TRUE(out && out->set_ioproxy(&proxy));
  OIIO::ImageSpec spec(int(kWide), int(kTall), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("png:compressionLevel", 1);
  EXPECT_TRUE(out->open("quarters.png", spec)) << out->geterror();
  std::vector<uint8_t> row(size_t(kWide) * 3);
  for (uint32_t y = 0; y < kTall; ++y) {
    for (uint32_t x = 0; x < kWide; ++x) std::memcpy(&row[size_t(x) * 3], quarter_colour(x, y).data(), 3);
    EXPECT_TRUE(out->write_scanline(int(y), 0, OIIO::TypeDesc::UINT8, row.data()));
  }
  EXPECT_TRUE(out->close());
  out.reset();
  return bytes;
}

// A GLB of the square |x|, |y| <= 1 facing +Z, unlit, its base colour the PNG. Its UV runs
// from v = v_top at the top edge to 1 at the bottom, so the frame shows rows on both sides
// of the split.
std::vector<uint8_t> square_glb(const std::vector<uint8_t>& png, float v_top) {
  std::vector<uint8_t> bin;
  json views = json::array();
  const auto add = [&](const void* data, size_t size) {
    views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}});
    bin.insert(bin.end(), static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + size);
    while (bin.size() % 4 != 0) bin.push_back(0);
    return views.size() - 1;
  };
  const float positions[] = {-1, 1, 0, 1, 1, 0, 1, -1, 0, -1, -1, 0};
  const float uvs[] = {0, v_top, 1, v_top, 1, 1, 0, 1};
  const uint32_t indices[] = {0, 3, 2, 0, 2, 1};
  const size_t p = add(positions, sizeof(positions)), t = add(uvs, sizeof(uvs)), i = add(indices, sizeof(indices));
  const size_t image = add(png.data(), png.size());
  const json primitive = {{"attributes", {{"POSITION", p}, {"TEXCOORD_0", t}}}, {"indices", i}, {"material", 0}};
  const json material = {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                         {"extensions", {{"KHR_materials_unlit", json::object()}}}};
  json doc = {{"asset", {{"version", "2.0"}}}, {"scene", 0}};
  doc["extensionsUsed"] = json::array({"KHR_materials_unlit"});
  doc["scenes"] = json::array({{{"nodes", json::array({0})}}});
  doc["nodes"] = json::array({{{"mesh", 0}}});
  doc["meshes"] = json::array({{{"primitives", json::array({primitive})}}});
  doc["materials"] = json::array({material});
  doc["textures"] = json::array({{{"source", 0}}});
  doc["images"] = json::array({{{"bufferView", image}, {"mimeType", "image/png"}}});
  doc["accessors"] = json::array(
      {{{"bufferView", p}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"},
        {"min", json::array({-1, -1, 0})}, {"max", json::array({1, 1, 0})}},
       {{"bufferView", t}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
       {{"bufferView", i}, {"componentType", 5125}, {"count", 6}, {"type", "SCALAR"}}});
  doc["bufferViews"] = views;
  doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
  std::string text = doc.dump();
  while (text.size() % 4 != 0) text.push_back(' ');
  std::vector<uint8_t> glb;
  const auto word = [&](uint32_t w) {
    for (int k = 0; k < 4; ++k) glb.push_back(uint8_t(w >> (8 * k)));
  };
  word(0x46546C67);  // "glTF"
  word(2);
  word(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  word(uint32_t(text.size()));
  word(0x4E4F534A);  // "JSON"
  glb.insert(glb.end(), text.begin(), text.end());
  word(uint32_t(bin.size()));
  word(0x004E4942);  // "BIN"
  glb.insert(glb.end(), bin.begin(), bin.end());
  return glb;
}

// The square fills the 64 x 64 frame, UV v from 0.88 at the top row to 1 at the bottom: the
// split (v = 4096 / 4352 = 0.941) runs across the middle of the frame.
TEST_F(GpuTest, ATextureLargerThanLavapipesStorageRangeShowsItsColours) {
  const fs::path dir = fs::temp_directory_path() / ("pem-large-texture-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "quarters.glb";
  {
    const std::vector<uint8_t> glb = square_glb(quarters_png(), 0.88f);
    std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(glb.data()), std::streamsize(glb.size()));
  }
  pem::api::RenderRequest request;
  request.scene = file.string();
  request.camera = pem::Camera{{0, 0, 1.7320508}, {0, 0, 0}, {0, 1, 0}, 60};
  request.width = request.height = 64;
  request.lights = 4;
  request.shadow_map_size = 128;
  request.pem_width = 32;
  const auto result = pem::api::render(gpu(), request);
  fs::remove_all(dir);
  ASSERT_TRUE(result.ok()) << result.error().message;
  // Pixel centres well inside each quarter: columns at u = 0.16 and 0.84, rows at
  // v = 0.88 + 0.12 x 0.16 (above the split) and 0.88 + 0.12 x 0.84 (below it).
  for (uint32_t y : {10u, 54u})
    for (uint32_t x : {10u, 54u}) {
      const uint32_t tx = x < 32 ? 0 : kWide - 1, ty = y < 32 ? 0 : kTall - 1;
      const std::array<uint8_t, 3> expected = quarter_colour(tx, ty);
      const float* got = result->frame.at(x, y);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(got[c], expected[size_t(c)] / 255.0f) << "pixel " << x << "," << y << " channel " << c;
    }
}

}  // namespace
