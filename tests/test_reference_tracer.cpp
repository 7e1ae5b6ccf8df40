#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include "embree_scene.hpp"
#include "frame/camera.hpp"
#include "image/image_io.hpp"
#include "probe/equirect.hpp"
#include "reference_job.hpp"
#include "scene/gltf_import.hpp"
#include "reference_tracer.hpp"
#include "render_request.hpp"
#include "shared_assets.hpp"

namespace {

// Appends a quad a-b-c-d (counter-clockwise seen from the side `n` points to) with UVs
// (0,0) (1,0) (1,1) (0,1) and one primitive of `material`.
void add_quad(pem::Scene& s, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n, uint32_t material) {
  const auto base = uint32_t(s.positions.size());
  const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  int k = 0;
  for (const auto& p : {a, b, c, d}) {
    s.positions.push_back(p);
    s.normals.push_back(n);
    s.uv0.push_back(uvs[k++]);
    s.uv1.push_back(glm::vec2(0));
    s.colors.push_back(glm::vec4(1));
    s.tangents.push_back(glm::vec4(0));
  }
  const auto first = uint32_t(s.indices.size());
  for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) s.indices.push_back(base + i);
  s.primitives.push_back({first, 6, material});
  if (s.materials.size() <= material) s.materials.resize(material + 1);
  s.bounds = pem::triangle_bounds(s);
}

// A square ground of half-size h at y = 0, facing up.
pem::Scene ground(float h) {
  pem::Scene s;
  add_quad(s, {-h, 0, h}, {h, 0, h}, {h, 0, -h}, {-h, 0, -h}, {0, 1, 0}, 0);
  return s;
}

// Smooth and distinct in every channel, so a wrong direction or interpolation shows.
pem::Image smooth_probe(uint32_t w, uint32_t h) {
  auto probe = pem::Image::make(w, h, 3);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const auto d = pem::uv_to_direction({(x + 0.5) / w, (y + 0.5) / h});
      probe.at(x, y)[0] = float(1.5 + d.x + 0.3 * std::sin(7.0 * x / w * 2 * std::numbers::pi));
      probe.at(x, y)[1] = float(1.5 + d.y);
      probe.at(x, y)[2] = float(1.5 + d.z + 0.2 * std::cos(5.0 * y / h * std::numbers::pi));
    }
  return probe;
}

// Black but for one bright texel toward `sun`.
pem::Image sun_probe(const glm::dvec3& sun, float radiance) {
  auto probe = pem::Image::make(128, 64, 3);
  const auto uv = pem::direction_to_uv(glm::normalize(sun));
  float* p = probe.at(uint32_t(uv.x * 128), uint32_t(uv.y * 64));
  p[0] = p[1] = p[2] = radiance;
  return probe;
}

pem::CameraBasis basis(const pem::Camera& camera, uint32_t size) { return *pem::make_camera_basis(camera, size, size); }

pem::ReferenceFrame render(const pem::Scene& scene, const pem::Image& probe, const pem::CameraBasis& camera,
                           const pem::ReferenceShading& shading, uint32_t samples, uint64_t seed = 1,
                           double rotation = 0.0, uint32_t threads = 0) {
  pem::ReferenceOptions options;
  options.samples = samples;
  options.seed = seed;
  options.threads = threads;
  auto out = pem::render_reference(scene, probe, pem::Degrees{rotation}, camera, shading, options);
  EXPECT_TRUE(out.ok()) << out.error().message;
  return out.ok() ? *out : pem::ReferenceFrame{};
}

pem::ReferenceShading material(pem::ReferenceMaterial m, double g = 0.0) {
  pem::ReferenceShading s;
  s.material = m;
  s.glossiness = pem::Glossiness{g};
  s.background = pem::Background::Transparent;
  return s;
}

// The pixel that world point p projects into.
std::pair<uint32_t, uint32_t> pixel_of(const pem::CameraBasis& b, const glm::dvec3& p) {
  const glm::dvec3 d = p - b.position;
  const double z = glm::dot(d, b.forward);
  const double nx = glm::dot(d, b.right) / z / b.tan_half_x, ny = glm::dot(d, b.up) / z / b.tan_half_y;
  return {uint32_t((nx + 1) / 2 * b.width), uint32_t((1 - ny) / 2 * b.height)};
}

TEST(ReferenceTracer, WhiteLambertPlaneUnderAUniformProbeIsOneAtEveryScale) {
  const auto probe = pem::Image::make(64, 32, 3, 1.0f);
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    SCOPED_TRACE(scale);
    const auto camera = basis({{0, 3.0 * scale, 1.0 * scale}, {0, 0, 0}, {0, 1, 0}, 40}, 24);
    const auto out = render(ground(10 * scale), probe, camera, material(pem::ReferenceMaterial::Lambert), 64);
    double se = 0;
    size_t n = 0;
    for (uint32_t y = 0; y < 24; ++y)
      for (uint32_t x = 0; x < 24; ++x) {
        ASSERT_EQ(out.frame.at(x, y)[3], 1.0f);
        for (int c = 0; c < 3; ++c, ++n) se += std::pow(out.frame.at(x, y)[c] - 1.0, 2);
      }
    // A shadow acne texel would fall far below 1; the error is the estimated noise.
    ASSERT_GT(out.noise_rel_rms, 0.0);
    EXPECT_LT(std::sqrt(se / double(n)), 2.0 * out.noise_rel_rms);
  }
}

TEST(ReferenceTracer, EveryGlossinessIntegratesAUniformProbeToTheAlbedo) {
  // The lobe is normalised over the sphere and nothing occludes a lone plane, so any g
  // gives the albedo exactly, huge exponents and g = 0 and 1 included.
  const auto probe = pem::Image::make(64, 32, 3, 2.0f);
  pem::Scene scene = ground(10);
  scene.materials[0].base_color_factor = glm::vec4(0.25f, 0.5f, 1.0f, 1.0f);
  const auto camera = basis({{0, 3, 1}, {0, 0, 0}, {0, 1, 0}, 40}, 16);
  for (double g : {0.0, 0.5, 0.9, 0.999999, 1.0 - 1e-12, 1.0}) {
    SCOPED_TRACE(g);
    const auto out = render(scene, probe, camera, material(pem::ReferenceMaterial::Uniform, g), 32);
    double se = 0, sum = 0;
    for (uint32_t y = 0; y < 16; ++y)
      for (uint32_t x = 0; x < 16; ++x)
        for (int c = 0; c < 3; ++c) {
          const double v = out.frame.at(x, y)[c], expected = 2.0 * scene.materials[0].base_color_factor[c];
          ASSERT_TRUE(std::isfinite(v));
          se += std::pow(v / expected - 1.0, 2);
          sum += v / expected;
        }
    const double n = 16 * 16 * 3;
    EXPECT_NEAR(sum / n, 1.0, 0.01);
    EXPECT_LT(std::sqrt(se / n), 3.0 * out.noise_rel_rms + 1e-6);
  }
}

TEST(ReferenceTracer, MirrorIsTheBilinearProbeLookupInTheMirrorDirection) {
  const auto probe = smooth_probe(32, 16);  // coarse, so bilinear interpolation matters
  pem::Scene scene;
  add_quad(scene, {-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}, {0, 0, 1}, 0);
  const glm::dvec3 eye(0.3, 0.2, 2.5);
  const auto camera = basis({eye, {0, 0, 0}, {0, 1, 0}, 50}, 32);
  for (double rotation : {0.0, 37.0}) {
    SCOPED_TRACE(rotation);
    const auto out = render(scene, probe, camera, material(pem::ReferenceMaterial::Mirror), 2, 1, rotation);
    int covered = 0;
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x) {
        if (out.frame.at(x, y)[3] == 0.0f) continue;
        ++covered;
        const glm::dvec3 d = pem::camera_ray(camera, x, y);
        const glm::dvec3 r(d.x, d.y, -d.z);
        const auto expected = pem::sample_bilinear(probe, pem::direction_to_uv(pem::world_to_probe(r, {rotation})));
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(out.frame.at(x, y)[c], expected[c], 1e-5 * expected[c]);
      }
    EXPECT_GT(covered, 300);
    EXPECT_EQ(out.noise_rel_rms, 0.0);
  }
}

TEST(ReferenceTracer, RotationTurnsTheEnvironmentCounterClockwiseSeenFromAbove) {
  // A bright texel at +X in the probe; looking toward -Z, it shows only once R = 90 has
  // carried it there. The scene is empty: the frame is background only.
  const auto probe = sun_probe({1, 0, 0}, 5.0f);
  pem::ReferenceShading shading;
  shading.background = pem::Background::Probe;
  const auto camera = basis({{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 10}, 9);
  const auto turned = render(pem::Scene{}, probe, camera, shading, 2, 1, 90.0);
  const auto still = render(pem::Scene{}, probe, camera, shading, 2, 1, 0.0);
  const glm::dvec3 expected = pem::sample_bilinear(probe, pem::direction_to_uv({1, 0, 0}));
  EXPECT_NEAR(turned.frame.at(4, 4)[0], expected.x, 1e-5 * expected.x);
  EXPECT_GT(turned.frame.at(4, 4)[0], 1.0f);
  EXPECT_EQ(still.frame.at(4, 4)[0], 0.0f);
  EXPECT_EQ(turned.frame.at(4, 4)[3], 0.0f);
}

// White ground, and a red 2 m square blocker at height 0.5 whose half x < 0 (u < 0.5) has
// alpha 0; a sun low in +X, so that the shadow falls mostly clear of the blocker seen from
// above. The sun texel's bilinear spread (±2.8°) stays inside every shadow tested.
struct ShadowSetup {
  pem::Scene scene;
  glm::dvec3 sun;
  pem::CameraBasis camera;
};

ShadowSetup shadow_setup(pem::AlphaMode blocker_alpha) {
  ShadowSetup s;
  s.scene = ground(10);
  add_quad(s.scene, {-1, 0.5f, 1}, {1, 0.5f, 1}, {1, 0.5f, -1}, {-1, 0.5f, -1}, {0, 1, 0}, 1);
  pem::Texture half_clear;
  half_clear.width = 2;
  half_clear.height = 1;
  half_clear.rgba8 = {255, 255, 255, 0, 255, 255, 255, 255};
  half_clear.sampler.mag_filter = pem::Sampler::Filter::Nearest;
  s.scene.textures.push_back(half_clear);
  for (auto& m : s.scene.materials) {
    m.metallic_factor = 0.0f;
    m.roughness_factor = 1.0f;
  }
  s.scene.materials[1].base_color_factor = glm::vec4(1, 0, 0, 1);
  s.scene.materials[1].base_color_texture.texture = 0;
  s.scene.materials[1].alpha_mode = blocker_alpha;
  s.sun = pem::uv_to_direction({0.5 + 0.5 / 128, 25.5 / 64});
  s.camera = basis({{0, 6, 0}, {0, 0, 0}, {0, 0, -1}, 60}, 48);
  return s;
}

// Green: the ground reflects it, the blocker does not.
double green_at(const ShadowSetup& s, const pem::ReferenceFrame& out, const glm::dvec3& p) {
  const auto [x, y] = pixel_of(s.camera, p);
  return out.frame.at(x, y)[1];
}

// Where the ray from blocker point q away from the sun meets the ground.
glm::dvec3 shadow_of(const ShadowSetup& s, const glm::dvec3& q) { return q - s.sun * (q.y / s.sun.y); }

// The ground alone, with the same materials, view and sample streams: what every ground
// pixel shows where no blocker is in the way.
pem::ReferenceFrame ground_alone(const ShadowSetup& s, const pem::ReferenceShading& shading) {
  pem::Scene scene = s.scene;
  scene.primitives.resize(1);
  return render(scene, sun_probe(s.sun, 2000.0f), s.camera, shading, 16);
}

TEST(ReferenceTracer, ABlockerCastsTheSunsShadowOnThePlane) {
  const auto s = shadow_setup(pem::AlphaMode::Opaque);
  const auto shading = material(pem::ReferenceMaterial::Lambert);
  const auto out = render(s.scene, sun_probe(s.sun, 2000.0f), s.camera, shading, 16);
  const auto open = ground_alone(s, shading);
  const glm::dvec3 shadow = shadow_of(s, {0, 0.5, 0}), beside = shadow + glm::dvec3(0, 0, 2.0);
  ASSERT_GT(green_at(s, open, shadow), 0.1);
  EXPECT_LT(green_at(s, out, shadow), 1e-3 * green_at(s, open, shadow));
  EXPECT_NEAR(green_at(s, out, beside), green_at(s, open, beside), 1e-3 * green_at(s, open, beside));
}

TEST(ReferenceTracer, AlphaMaskCutOutLetsTheSunThroughWhereAlphaIsBelowTheCutoff) {
  const auto s = shadow_setup(pem::AlphaMode::Mask);
  const auto shading = material(pem::ReferenceMaterial::MetallicRoughness);
  const auto out = render(s.scene, sun_probe(s.sun, 2000.0f), s.camera, shading, 16);
  const auto open = ground_alone(s, shading);
  const glm::dvec3 behind_clear = shadow_of(s, {-0.5, 0.5, 0}), behind_opaque = shadow_of(s, {0.5, 0.5, 0});
  ASSERT_GT(green_at(s, open, behind_opaque), 0.1);
  EXPECT_NEAR(green_at(s, out, behind_clear), green_at(s, open, behind_clear), 1e-3 * green_at(s, open, behind_clear));
  EXPECT_LT(green_at(s, out, behind_opaque), 1e-3 * green_at(s, open, behind_opaque));
  // Camera rays pass the cut-out half too: the lit ground shows through it.
  const glm::dvec3 through(-0.1, 0.5, 0);
  EXPECT_NEAR(green_at(s, out, through), green_at(s, open, through), 1e-3 * green_at(s, open, through));
}

// A plane and a blocker under a smooth sky: noise everywhere, shadows included.
struct NoisyScene {
  ShadowSetup setup = shadow_setup(pem::AlphaMode::Opaque);
  pem::Image probe = smooth_probe(64, 32);
  pem::CameraBasis camera = basis({{0, 6, 0}, {0, 0, 0}, {0, 0, -1}, 60}, 24);
};

TEST(ReferenceTracer, TheSameSeedGivesBitIdenticalFramesWhateverTheThreadCount) {
  const NoisyScene n;
  const auto shading = material(pem::ReferenceMaterial::Lambert);
  const auto one = render(n.setup.scene, n.probe, n.camera, shading, 8, 7, 0.0, 1);
  const auto three = render(n.setup.scene, n.probe, n.camera, shading, 8, 7, 0.0, 3);
  ASSERT_EQ(one.frame.pixels.size(), three.frame.pixels.size());
  EXPECT_EQ(one.frame.pixels, three.frame.pixels);
  EXPECT_EQ(one.noise_rel_rms, three.noise_rel_rms);
}

TEST(ReferenceTracer, DifferentSeedsGiveDifferentFrames) {
  const NoisyScene n;
  const auto shading = material(pem::ReferenceMaterial::Lambert);
  const auto a = render(n.setup.scene, n.probe, n.camera, shading, 8, 1);
  const auto b = render(n.setup.scene, n.probe, n.camera, shading, 8, 2);
  size_t differing = 0;
  for (size_t i = 0; i < a.frame.pixels.size(); ++i) differing += a.frame.pixels[i] != b.frame.pixels[i];
  EXPECT_GT(differing, a.frame.pixels.size() / 2);
}

TEST(ReferenceTracer, NoiseEstimateAtLeastHalvesWhenTheSamplesQuadruple) {
  const NoisyScene n;
  const auto shading = material(pem::ReferenceMaterial::Lambert);
  const auto coarse = render(n.setup.scene, n.probe, n.camera, shading, 16);
  const auto fine = render(n.setup.scene, n.probe, n.camera, shading, 64);
  ASSERT_GT(fine.noise_rel_rms, 0.0);
  // 2 for independent samples; the stratified sequences converge faster (up to 8 for a
  // smooth integrand).
  const double ratio = coarse.noise_rel_rms / fine.noise_rel_rms;
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 8.0);
}

TEST(ReferenceTracer, BadInputIsAnErrorNotACrash) {
  const auto camera = basis({{0, 3, 1}, {0, 0, 0}, {0, 1, 0}, 40}, 4);
  const auto probe = pem::Image::make(8, 4, 3, 1.0f);
  pem::Scene broken = ground(1);
  broken.indices[2] = 99;
  pem::ReferenceOptions options;
  auto out = pem::render_reference(broken, probe, {}, camera, {}, options);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(out.error().message.find("index 99"), std::string::npos) << out.error().message;
  auto negative = probe;
  negative.pixels[5] = -1.0f;
  EXPECT_FALSE(pem::render_reference(ground(1), negative, {}, camera, {}, options).ok());
  options.samples = 1;
  EXPECT_FALSE(pem::render_reference(ground(1), probe, {}, camera, {}, options).ok());
}

TEST(ReferenceTracer, AReferenceQualityRequestRendersOnTheCpuAndNotesItsNoise) {
  auto request = pem::api::parse_render_request_text(
      R"({"quality": "reference", "samples": 8, "width": 16, "height": 12, "material_override": "lambert"})");
  ASSERT_TRUE(request.ok()) << request.error().message;
  auto result = pem::api::render_reference_job(*request);
  ASSERT_TRUE(result.ok()) << result.error().message;
  EXPECT_EQ(result->frame.width, 16u);
  EXPECT_EQ(result->frame.height, 12u);
  EXPECT_EQ(result->frame.channels, 4u);
  ASSERT_TRUE(result->noise_rel_rms.has_value());
  EXPECT_GT(*result->noise_rel_rms, 0.0);
  bool noted = false;
  for (const auto& note : result->notes) noted |= note.rfind("reference: 8 samples per pixel, noise_rel_rms ", 0) == 0;
  EXPECT_TRUE(noted);
}

TEST(ReferenceTracer, ARequestsSeedPicksTheTracersSequence) {
  const auto frame = [](const char* seed) {
    auto request = pem::api::parse_render_request_text(
        std::string(R"({"quality": "reference", "samples": 4, "width": 16, "height": 12, "material_override": "lambert")") +
        seed + "}");
    EXPECT_TRUE(request.ok()) << request.error().message;
    auto result = pem::api::render_reference_job(*request);
    EXPECT_TRUE(result.ok()) << result.error().message;
    return result->frame.pixels;
  };
  const auto unseeded = frame(""), one = frame(R"(, "seed": 1)"), two = frame(R"(, "seed": 2)");
  EXPECT_EQ(unseeded, one);  // 1 is the default
  size_t differing = 0;
  for (size_t i = 0; i < one.size(); ++i) differing += one[i] != two[i];
  EXPECT_GT(differing, one.size() / 4);
}

// ---- Agreement with the Cycles references in ../shared/reference/cases ----

std::vector<std::string> shared_case_names() {
  std::vector<std::string> names;
  const auto dir = pem::testing::shared_dir() / "reference/cases";
  if (std::filesystem::is_directory(dir))
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  // Without ../shared one placeholder case runs, to say it was skipped.
  if (names.empty()) names.push_back("shared_absent");
  return names;
}

class ReferenceTracerAgainstCycles : public ::testing::TestWithParam<std::string> {};

// Enough for the tracer's own noise to stay well under the bound, at under a minute a case
// on two shared cores.
constexpr uint32_t kCaseSamples = 1024;

// The case as the conventions define it: the Cycles images decode each sRGB texel before
// filtering and give primitives without a material glTF's white default, as the tracer does.
struct CyclesCase {
  pem::Scene scene;
  pem::Image probe;
  pem::CameraBasis camera;
  pem::ReferenceShading shading;
  double rotation = 0.0;
};

CyclesCase load_case(const pem::api::RenderRequest& r) {
  CyclesCase c;
  auto scene = pem::import_gltf(r.scene);
  EXPECT_TRUE(scene.ok()) << scene.error().message;
  c.scene = std::move(*scene);
  auto probe = pem::read_probe(r.probe);
  EXPECT_TRUE(probe.ok()) << probe.error().message;
  c.probe = std::move(probe->image);
  c.camera = *pem::make_camera_basis(*r.camera, r.width, r.height);
  c.shading.material = r.material_override == pem::api::MaterialOverride::Mirror ? pem::ReferenceMaterial::Mirror
                                                                                 : pem::ReferenceMaterial::Lambert;
  c.shading.background = r.background;
  c.rotation = r.probe_rotation_deg;
  return c;
}

// Whether two triangles that meet carry different UVs or normals at a corner they share:
// a seam, where what the surface shows jumps without any depth edge.
bool seam_between(const pem::Scene& scene, uint32_t a, uint32_t b) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const uint32_t va = scene.indices[3 * size_t(a) + size_t(i)], vb = scene.indices[3 * size_t(b) + size_t(j)];
      if (va == vb || scene.positions[va] != scene.positions[vb]) continue;
      if (glm::distance(scene.uv0[va], scene.uv0[vb]) > 1e-6f) return true;
      if (glm::dot(glm::normalize(scene.normals[va]), glm::normalize(scene.normals[vb])) < 0.9999f) return true;
    }
  return false;
}

// Cycles spreads a pixel's samples about its centre (every one within about 0.01 px: the
// reference set's README); the tracer shoots the centre. Where the samples reach across a
// discontinuity of what the pixel shows, the two see different things however many samples
// they take: rays at that radius around the centre that miss, that hit a point off the centre hit's triangle plane by more
// than the footprint's own width (a crease or curvature stays within it), or that hit a
// triangle across a UV or normal seam mark the pixel.
bool footprint_crosses_discontinuity(const pem::reference::EmbreeScene& rt, const pem::Scene& scene,
                                     const pem::CameraBasis& c, uint32_t x, uint32_t y) {
  constexpr double kRadius = 0.01;  // pixels
  const auto ray = [&](double dx, double dy) { return pem::camera_ray_at(c, x + 0.5 + dx, y + 0.5 + dy); };
  const auto point = [&](const pem::reference::RayHit& h) {
    glm::dvec3 p(0.0);
    const double w[3] = {1.0 - h.u - h.v, h.u, h.v};
    for (int k = 0; k < 3; ++k) p += w[k] * glm::dvec3(scene.positions[scene.indices[3 * size_t(h.triangle) + size_t(k)]]);
    return p;
  };
  const auto centre = rt.intersect(c.position, ray(0, 0));
  if (!centre) return false;
  const auto corner = [&](int k) { return glm::dvec3(scene.positions[scene.indices[3 * size_t(centre->triangle) + size_t(k)]]); };
  const glm::dvec3 p = point(*centre);
  const glm::dvec3 plane = glm::normalize(glm::cross(corner(1) - corner(0), corner(2) - corner(0)));
  const double width = glm::length(p - c.position) * kRadius * 2.0 * c.tan_half_y / c.height;
  for (int k = 0; k < 8; ++k) {
    const double angle = k * std::numbers::pi / 4;
    const auto h = rt.intersect(c.position, ray(kRadius * std::cos(angle), kRadius * std::sin(angle)));
    if (!h || std::abs(glm::dot(point(*h) - p, plane)) > width) return true;
    if (h->triangle != centre->triangle && seam_between(scene, centre->triangle, h->triangle)) return true;
  }
  return false;
}

TEST_P(ReferenceTracerAgainstCycles, MatchesTheCyclesImageWithinItsNoise) {
  PEM_REQUIRE_SHARED();
  const auto shared = pem::testing::shared_dir();
  const auto json_path = shared / "reference/cases" / (GetParam() + ".json");
  std::ifstream in(json_path);
  std::stringstream text;
  text << in.rdbuf();
  auto request = pem::api::parse_render_request_text(text.str());
  ASSERT_TRUE(request.ok()) << request.error().message;
  const auto json = nlohmann::json::parse(text.str());
  const double case_noise = json["reference"]["noise_rel_rms"].get<double>();
  const bool all_pixels = json["background"] == "probe";

  const auto start = std::chrono::steady_clock::now();
  const CyclesCase cycles = load_case(pem::api::resolve_paths(*request, shared));
  pem::ReferenceOptions options;
  options.samples = kCaseSamples;
  auto traced = pem::render_reference(cycles.scene, cycles.probe, pem::Degrees{cycles.rotation}, cycles.camera,
                                 cycles.shading, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(traced.ok()) << traced.error().message;
  auto ref = pem::read_image(json_path.parent_path() / json["reference"]["image"].get<std::string>());
  ASSERT_TRUE(ref.ok()) << ref.error().message;
  const pem::Image& test = traced->frame;
  ASSERT_EQ(test.width, ref->width);
  ASSERT_EQ(test.height, ref->height);
  ASSERT_EQ(ref->channels, 4u);

  // Over the pixels the reference covers (every pixel with a probe background), leaving out
  // those whose coverage the two disagree on (README: edge mismatch); the bound holds
  // without the pixels whose Cycles footprint crosses a discontinuity, the full figure is shown.
  auto rt = pem::reference::EmbreeScene::build(cycles.scene, false);
  ASSERT_TRUE(rt.ok()) << rt.error().message;
  double se_all = 0, se_kept = 0, sum_all = 0, sum_kept = 0;
  size_t mismatched = 0, covered = 0, straddling = 0;
  for (uint32_t y = 0; y < ref->height; ++y)
    for (uint32_t x = 0; x < ref->width; ++x) {
      const float a_ref = ref->at(x, y)[3], a_test = test.at(x, y)[3];
      const bool mismatch = std::abs(a_ref - a_test) > 0.5f;
      mismatched += mismatch;
      if (mismatch || !(all_pixels || a_ref > 0.99f)) continue;
      double se = 0, value = 0;
      for (int c = 0; c < 3; ++c) {
        se += std::pow(double(test.at(x, y)[c]) - ref->at(x, y)[c], 2);
        value += ref->at(x, y)[c];
      }
      ++covered;
      se_all += se;
      sum_all += value;
      if (footprint_crosses_discontinuity(*rt, cycles.scene, cycles.camera, x, y)) {
        ++straddling;
        continue;
      }
      se_kept += se;
      sum_kept += value;
    }
  ASSERT_GT(covered, straddling);
  const auto rel_rmse = [](double se, double sum, size_t pixels) {
    return std::sqrt(se / (3.0 * double(pixels))) / (sum / (3.0 * double(pixels)));
  };
  const double full = rel_rmse(se_all, sum_all, covered), kept = rel_rmse(se_kept, sum_kept, covered - straddling);
  const double bound = std::max(0.015, 3.0 * case_noise);
  const double mismatch_fraction = double(mismatched) / (double(ref->width) * ref->height);
  std::printf("%s: relRMSE %.3f%% without the %zu pixels (%.2f%%) whose footprint crosses a discontinuity, %.3f%% with "
              "them (bound %.3f%%); tracer noise %.3f%%, Cycles noise %.3f%%; coverage mismatch %.3f%%; %u samples, "
              "%.1f s\n",
              GetParam().c_str(), 100 * kept, straddling, 100.0 * double(straddling) / double(covered), 100 * full,
              100 * bound, 100 * traced->noise_rel_rms, 100 * case_noise, 100 * mismatch_fraction, traced->samples,
              seconds);
  EXPECT_LE(kept, bound);
  // The bound still speaks for 99 % of the covered pixels.
  EXPECT_LT(double(straddling), 0.01 * double(covered));
  EXPECT_LT(mismatch_fraction, 0.005);
}

INSTANTIATE_TEST_SUITE_P(ReferenceTracerCases, ReferenceTracerAgainstCycles, ::testing::ValuesIn(shared_case_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
