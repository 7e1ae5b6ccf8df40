#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <regex>
#include <span>
#include <string>
#include <vector>

#include <unistd.h>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image_io.hpp"
#include "scene/gltf_import.hpp"
#include "scene/uri_policy.hpp"
#include "shared_assets.hpp"
#include "test_inputs.hpp"

namespace {

using pem::testing::base64;

namespace fs = std::filesystem;
using nlohmann::json;
using pem::ErrorCode;
using pem::Scene;
using pem::SceneLimits;

constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123, kUnsignedInt = 5125,
              kFloat = 5126;


size_t components(const std::string& type) {
  return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : 4;
}

// A glTF document under construction; its one buffer is embedded as a base64 data: URI.
struct GltfBuilder {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<uint8_t> bin;

  template <class T>
  int view(const std::vector<T>& values, int stride = 0) {
    const size_t offset = bin.size();
    const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
    bin.insert(bin.end(), bytes, bytes + values.size() * sizeof(T));
    while (bin.size() % 4 != 0) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
    if (stride != 0) v["byteStride"] = stride;
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size() - 1);
  }
  int accessor(int view_index, int component_type, size_t count, const std::string& type, bool normalized = false) {
    json a = {{"bufferView", view_index}, {"componentType", component_type}, {"count", count}, {"type", type}};
    if (normalized) a["normalized"] = true;
    doc["accessors"].push_back(a);
    return int(doc["accessors"].size() - 1);
  }
  int floats(const std::vector<float>& values, const std::string& type) {
    return accessor(view(values), kFloat, values.size() / components(type), type);
  }
  int indices(const std::vector<uint16_t>& values) {
    return accessor(view(values), kUnsignedShort, values.size(), "SCALAR");
  }
  int mesh(const json& primitives, const std::string& name = "") {
    json m = {{"primitives", primitives}};
    if (!name.empty()) m["name"] = name;
    doc["meshes"].push_back(m);
    return int(doc["meshes"].size() - 1);
  }
  int node(const json& n) {
    doc["nodes"].push_back(n);
    return int(doc["nodes"].size() - 1);
  }
  // One scene holding `roots`.
  void scene(const std::vector<int>& roots) {
    doc["scenes"] = json::array({{{"nodes", roots}}});
    doc["scene"] = 0;
  }
  // A mesh with `primitive`, on a node with `node_fields`, alone in scene 0.
  void single(const json& primitive, json node_fields = json::object(), const std::string& name = "") {
    node_fields["mesh"] = mesh(json::array({primitive}), name);
    scene({node(node_fields)});
  }
  fs::path write(const fs::path& path) {
    if (!bin.empty())
      doc["buffers"] = json::array(
          {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    fs::create_directories(path.parent_path());
    std::ofstream(path) << doc.dump();
    return path;
  }
};

// A triangle in the z = 0 plane, counter-clockwise seen from +Z.
json triangle(GltfBuilder& b, const std::vector<float>& positions = {0, 0, 0, 1, 0, 0, 0, 1, 0}) {
  return {{"attributes", {{"POSITION", b.floats(positions, "VEC3")}}}};
}

glm::vec3 geometric_normal(const Scene& scene, size_t triangle) {
  const glm::vec3& a = scene.positions[scene.indices[3 * triangle]];
  const glm::vec3& b = scene.positions[scene.indices[3 * triangle + 1]];
  const glm::vec3& c = scene.positions[scene.indices[3 * triangle + 2]];
  return glm::normalize(glm::cross(b - a, c - a));
}

void expect_near(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-5f) {
  EXPECT_NEAR(actual.x, expected.x, tolerance);
  EXPECT_NEAR(actual.y, expected.y, tolerance);
  EXPECT_NEAR(actual.z, expected.z, tolerance);
}

bool has_warning(const Scene& scene, const std::string& part) {
  for (const std::string& w : scene.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

// A 4 × 4 RGBA PNG whose texel (x, y) is (x/3, y/3, 0.5, 1).
std::vector<uint8_t> gradient_png() {
  pem::Image image = pem::Image::make(4, 4, 4);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      float* p = image.at(x, y);
      p[0] = float(x) / 3.0f, p[1] = float(y) / 3.0f, p[2] = 0.5f, p[3] = 1.0f;
    }
  auto png = pem::encode_image(image, {pem::ImageFormat::Png});
  EXPECT_TRUE(png.ok());
  return png.ok() ? *png : std::vector<uint8_t>{};
}

class GltfImport : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("pem-gltf-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  pem::Expected<Scene> load(GltfBuilder& builder, const SceneLimits& limits = {}) {
    return pem::import_gltf(builder.write(dir_ / "model" / "scene.gltf"), limits);
  }
  Scene load_ok(GltfBuilder& builder) {
    auto scene = load(builder);
    EXPECT_TRUE(scene.ok()) << scene.error().message;
    return scene.ok() ? std::move(*scene) : Scene{};
  }
  // A quad facing +Z with an upright texture layout (v = 0 at the top, y = 1) and a normal map.
  json normal_mapped_quad(GltfBuilder& b, bool with_file_tangents) {
    b.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(gradient_png())}}});
    b.doc["textures"] = json::array({{{"source", 0}}});
    b.doc["materials"] = json::array({{{"normalTexture", {{"index", 0}}}}});
    json primitive = {{"attributes",
                       {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3")},
                        {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")},
                        {"TEXCOORD_0", b.floats({0, 1, 1, 1, 1, 0, 0, 0}, "VEC2")}}},
                      {"indices", b.indices({0, 1, 2, 0, 2, 3})},
                      {"material", 0}};
    if (with_file_tangents)
      primitive["attributes"]["TANGENT"] = b.floats({1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}, "VEC4");
    return primitive;
  }

  fs::path dir_;
};

TEST_F(GltfImport, NegativeScaleNodeFlipsWindingSoFrontFacesStayCounterClockwise) {
  GltfBuilder b;
  json primitive = triangle(b);
  primitive["attributes"]["NORMAL"] = b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  b.single(primitive, {{"scale", {-1, 1, 1}}});
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.triangle_count(), 1u);
  // Mirroring x keeps a +Z-facing triangle facing +Z: winding and normals must agree on it.
  expect_near(geometric_normal(scene, 0), {0, 0, 1});
  expect_near(scene.normals[scene.indices[0]], {0, 0, 1});
}

TEST_F(GltfImport, TrsAndTheEquivalentMatrixGiveTheSameWorldPositions) {
  GltfBuilder b;
  const int mesh = b.mesh(json::array({triangle(b)}));
  // T(1, 2, 3) · R(90° about +Y) · S(2, 3, 4), and the same written as a column-major matrix.
  const double s = std::sqrt(0.5);
  const int trs = b.node({{"mesh", mesh}, {"translation", {1, 2, 3}}, {"rotation", {0, s, 0, s}}, {"scale", {2, 3, 4}}});
  const int matrix = b.node({{"mesh", mesh}, {"matrix", {0, 0, -2, 0, 0, 3, 0, 0, 4, 0, 0, 0, 1, 2, 3, 1}}});
  b.scene({trs, matrix});
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.triangle_count(), 2u);
  for (size_t k = 0; k < 3; ++k)
    expect_near(scene.positions[scene.indices[k]], scene.positions[scene.indices[3 + k]]);
  expect_near(scene.positions[scene.indices[1]], {1, 2, 1});  // (1, 0, 0) scaled to x = 2, turned to -Z
}

TEST_F(GltfImport, ChildNodesComposeWithTheirParentTransform) {
  GltfBuilder b;
  const int child = b.node({{"mesh", b.mesh(json::array({triangle(b)}))}, {"translation", {0, 0, 5}}});
  b.scene({b.node({{"children", {child}}, {"scale", {2, 2, 2}}})});
  const Scene scene = load_ok(b);
  expect_near(scene.positions[scene.indices[1]], {2, 0, 10});
}

TEST_F(GltfImport, SceneIndexSelectsWhichSceneIsRendered) {
  GltfBuilder b;
  const int mesh = b.mesh(json::array({triangle(b)}));
  b.node({{"mesh", mesh}});
  b.node({{"mesh", mesh}, {"translation", {10, 0, 0}}});
  b.doc["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1}}}});
  b.doc["scene"] = 1;
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.triangle_count(), 1u);
  EXPECT_FLOAT_EQ(scene.bounds.min.x, 10.0f);
}

TEST_F(GltfImport, WithoutScenesEveryRootNodeIsRendered) {
  GltfBuilder b;
  const int mesh = b.mesh(json::array({triangle(b)}));
  const int child = b.node({{"mesh", mesh}});
  b.node({{"mesh", mesh}, {"children", {child}}});
  b.node({{"mesh", mesh}});
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.triangle_count(), 3u);  // two roots, and the child once
}

TEST_F(GltfImport, NodeCycleIsRefused) {
  GltfBuilder b;
  b.node({{"children", {1}}});
  b.node({{"children", {0}}});
  b.scene({0});
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("reached twice"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, TriangleStripAlternatesWindingIntoCounterClockwiseTriangles) {
  GltfBuilder b;
  b.single({{"mode", 5},
            {"attributes",
             {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3")},
              {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")}}}});
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2}));
  for (size_t t = 0; t < scene.triangle_count(); ++t) expect_near(geometric_normal(scene, t), {0, 0, 1});
}

TEST_F(GltfImport, TriangleFanBecomesTrianglesAroundTheFirstVertex) {
  GltfBuilder b;
  b.single({{"mode", 6},
            {"attributes",
             {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0}, "VEC3")},
              {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")}}}});
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  for (size_t t = 0; t < scene.triangle_count(); ++t) expect_near(geometric_normal(scene, t), {0, 0, 1});
}

TEST_F(GltfImport, UnsignedByteIndicesAreRead) {
  GltfBuilder b;
  const std::vector<uint8_t> indices = {0, 1, 2, 2, 1, 3};
  b.single({{"attributes",
             {{"POSITION", b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3")},
              {"NORMAL", b.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3")}}},
            {"indices", b.accessor(b.view(indices), kUnsignedByte, indices.size(), "SCALAR")}});
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3}));
}

TEST_F(GltfImport, UnsignedIntIndicesAreRead) {
  GltfBuilder b;
  const std::vector<uint32_t> indices = {2, 1, 0};
  b.single({{"attributes", {{"POSITION", b.floats({0, 0, 0, 0, 1, 0, 1, 0, 0}, "VEC3")}}},
            {"indices", b.accessor(b.view(indices), kUnsignedInt, indices.size(), "SCALAR")}});
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.triangle_count(), 1u);
  expect_near(scene.positions[scene.indices[0]], {1, 0, 0});
}

TEST_F(GltfImport, QuantizedNormalizedShortPositionsAndByteNormalsDecode) {
  GltfBuilder b;
  b.doc["extensionsUsed"] = b.doc["extensionsRequired"] = json::array({"KHR_mesh_quantization"});
  // VEC3 of shorts padded to an 8-byte stride, as KHR_mesh_quantization lays them out.
  const std::vector<int16_t> positions = {0, 0, 0, 0, 32767, 0, 0, 0, 0, -32768, 0, 0};
  const std::vector<int8_t> normals = {0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0};
  const std::vector<uint8_t> uvs = {0, 0, 2, 0, 0, 2};  // unnormalized: the values themselves
  b.single({{"attributes",
             {{"POSITION", b.accessor(b.view(positions, 8), kShort, 3, "VEC3", true)},
              {"NORMAL", b.accessor(b.view(normals, 4), kByte, 3, "VEC3", true)},
              {"TEXCOORD_0", b.accessor(b.view(uvs), kUnsignedByte, 3, "VEC2")}}}},
           {{"scale", {2, 2, 2}}});
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.vertex_count(), 3u);
  expect_near(scene.positions[1], {2, 0, 0});
  expect_near(scene.positions[2], {0, -2, 0});  // -32768 clamps to -1
  expect_near(scene.normals[0], {0, 0, 1});
  EXPECT_EQ(scene.uv0[1], glm::vec2(2, 0));
}

TEST_F(GltfImport, MissingNormalsGiveFlatNormalsOnTheCounterClockwiseSide) {
  GltfBuilder b;
  json primitive = triangle(b, {0, 0, 0, 0, 1, 0, 1, 0, 0});  // clockwise from +Z: faces -Z
  primitive["indices"] = b.indices({0, 1, 2});
  b.single(primitive);
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.vertex_count(), 3u);
  for (const glm::vec3& n : scene.normals) expect_near(n, {0, 0, -1});
}

TEST_F(GltfImport, ZeroAndNanNormalsAreRecomputedFromTheFace) {
  GltfBuilder b;
  json primitive = triangle(b);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  primitive["attributes"]["NORMAL"] = b.floats({0, 0, 0, nan, 0, 0, 0, 0, 2}, "VEC3");
  b.single(primitive);
  const Scene scene = load_ok(b);
  for (const glm::vec3& n : scene.normals) expect_near(n, {0, 0, 1});
  EXPECT_TRUE(has_warning(scene, "2 normals were zero or not finite")) << scene.warnings.size();
}

TEST_F(GltfImport, NanPositionIsRefusedNamingMeshAndPrimitive) {
  GltfBuilder b;
  b.single(triangle(b, {0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0}), {}, "broken");
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("mesh 'broken' (0) primitive 0"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, OutOfRangeIndexIsRefused) {
  GltfBuilder b;
  json primitive = triangle(b);
  primitive["indices"] = b.indices({0, 1, 7});
  b.single(primitive);
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("index 7"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, AccessorReachingPastItsBufferViewIsRefused) {
  GltfBuilder b;
  const int view = b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
  b.single({{"attributes", {{"POSITION", b.accessor(view, kFloat, 1000, "VEC3")}}}});
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("do not fit bufferView"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, BufferViewReachingPastItsBufferIsRefused) {
  GltfBuilder b;
  b.single(triangle(b));
  b.doc["bufferViews"][0]["byteLength"] = 4096;
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("past the end of buffer"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, PointsAndLinesAreSkippedWithAWarning) {
  GltfBuilder b;
  json points = triangle(b);
  points["mode"] = 0;
  json lines = triangle(b, {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0});
  lines["mode"] = 1;
  b.scene({b.node({{"mesh", b.mesh(json::array({points, lines, triangle(b)}))}})});
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.triangle_count(), 1u);
  EXPECT_TRUE(has_warning(scene, "mode POINTS skipped"));
  EXPECT_TRUE(has_warning(scene, "mode LINES skipped"));
}

TEST_F(GltfImport, MorphTargetsRenderTheRestPoseWithAWarning) {
  GltfBuilder b;
  json primitive = triangle(b);
  primitive["targets"] = json::array({{{"POSITION", b.floats({0, 0, 5, 0, 0, 5, 0, 0, 5}, "VEC3")}}});
  b.single(primitive);
  const Scene scene = load_ok(b);
  EXPECT_FLOAT_EQ(scene.bounds.max.z, 0.0f);
  EXPECT_TRUE(has_warning(scene, "morph targets ignored"));
}

TEST_F(GltfImport, MissingColorsAndUvsTakeTheirDefaults) {
  GltfBuilder b;
  json primitive = triangle(b);
  primitive["attributes"]["COLOR_0"] = b.floats({1, 0, 0, 0, 1, 0, 0, 0, 1}, "VEC3");
  b.single(primitive);
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.colors[0], glm::vec4(1, 0, 0, 1));  // VEC3 colour gets alpha 1
  EXPECT_EQ(scene.uv0[0], glm::vec2(0, 0));
  EXPECT_EQ(scene.tangents[0], glm::vec4(0));  // no normal map, no tangent frame
}

TEST_F(GltfImport, PrimitiveWithoutMaterialGetsTheGltfDefaultMaterial) {
  GltfBuilder b;
  b.single(triangle(b));
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.primitives.size(), 1u);
  const pem::Material& m = scene.materials[scene.primitives[0].material];
  EXPECT_EQ(m.base_color_factor, glm::vec4(1));
  EXPECT_EQ(m.metallic_factor, 1.0f);
  EXPECT_EQ(m.roughness_factor, 1.0f);
}

TEST_F(GltfImport, EmissiveStrengthMultipliesTheEmissiveFactor) {
  GltfBuilder b;
  b.doc["materials"] = json::array(
      {{{"emissiveFactor", {1, 0.5, 0}}, {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}}}});
  json primitive = triangle(b);
  primitive["material"] = 0;
  b.single(primitive);
  const Scene scene = load_ok(b);
  EXPECT_EQ(scene.materials[0].emissive_factor, glm::vec3(4, 2, 0));
}

TEST_F(GltfImport, TextureTransformMatchesTheExtensionsOwnExample) {
  // KHR_texture_transform README: offset (0, 1), rotation π/2, scale 0.5 "utilizes only the
  // lower left quadrant of the source image, rotated clockwise 90°"; texCoord overrides.
  GltfBuilder b;
  b.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(gradient_png())}}});
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["materials"] = json::array({{{"pbrMetallicRoughness",
                                      {{"baseColorTexture",
                                        {{"index", 0},
                                         {"extensions",
                                          {{"KHR_texture_transform",
                                            {{"offset", {0, 1}},
                                             {"rotation", std::numbers::pi / 2},
                                             {"scale", {0.5, 0.5}},
                                             {"texCoord", 1}}}}}}}}}}});
  json primitive = triangle(b);
  primitive["material"] = 0;
  b.single(primitive);
  const Scene scene = load_ok(b);
  const pem::TextureRef& ref = scene.materials[0].base_color_texture;
  EXPECT_EQ(ref.texcoord, 1u);
  const auto at = [&](float u, float v) { return glm::vec2(ref.uv_transform * glm::vec3(u, v, 1)); };
  const auto expect_uv = [](glm::vec2 actual, glm::vec2 expected) {
    EXPECT_NEAR(actual.x, expected.x, 1e-6f);
    EXPECT_NEAR(actual.y, expected.y, 1e-6f);
  };
  expect_uv(at(0, 0), {0.0f, 1.0f});
  expect_uv(at(1, 0), {0.0f, 0.5f});
  expect_uv(at(1, 1), {0.5f, 0.5f});
  expect_uv(at(0, 1), {0.5f, 1.0f});
}

TEST_F(GltfImport, BaseColorTextureIsDecodedToRgba8AndMarkedSrgb) {
  GltfBuilder b;
  const std::vector<uint8_t> png = gradient_png();
  fs::create_directories(dir_ / "model");
  std::ofstream(dir_ / "model" / "gradient.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  b.doc["images"] = json::array({{{"uri", "gradient.png"}}});
  b.doc["samplers"] = json::array({{{"magFilter", 9728}, {"wrapS", 33071}, {"wrapT", 33648}}});
  b.doc["textures"] = json::array({{{"source", 0}, {"sampler", 0}}});
  b.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  json primitive = triangle(b);
  primitive["material"] = 0;
  b.single(primitive);
  const Scene scene = load_ok(b);
  ASSERT_EQ(scene.textures.size(), 1u);
  const pem::Texture& t = scene.textures[0];
  EXPECT_TRUE(t.srgb);
  ASSERT_EQ(t.width, 4u);
  ASSERT_EQ(t.height, 4u);
  const uint8_t* texel = &t.rgba8[(2 * 4 + 3) * 4];  // (x 3, y 2)
  EXPECT_EQ(texel[0], 255);
  EXPECT_EQ(texel[1], 170);
  EXPECT_EQ(texel[3], 255);
  EXPECT_EQ(t.sampler.mag_filter, pem::Sampler::Filter::Nearest);
  EXPECT_EQ(t.sampler.wrap_s, pem::Sampler::Wrap::Clamp);
  EXPECT_EQ(t.sampler.wrap_t, pem::Sampler::Wrap::Mirror);
}

TEST_F(GltfImport, TexturePixelLimitIsEnforcedBeforeDecoding) {
  GltfBuilder b;
  b.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(gradient_png())}}});
  b.doc["textures"] = json::array({{{"source", 0}}});
  b.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  json primitive = triangle(b);
  primitive["material"] = 0;
  b.single(primitive);
  SceneLimits limits;
  limits.max_texture_pixels = 15;  // the image has 16
  auto scene = load(b, limits);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::LimitExceeded);
  EXPECT_NE(scene.error().message.find("max_texture_pixels"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, NormalMapWithoutTangentsGetsTangentsAlongU) {
  GltfBuilder b;
  b.single(normal_mapped_quad(b, false));
  const Scene scene = load_ok(b);
  for (const glm::vec4& t : scene.tangents) {
    expect_near(glm::vec3(t), {1, 0, 0});
    EXPECT_EQ(t.w, 1.0f);  // bitangent cross(+Z, +X) = +Y points up the image
  }
}

TEST_F(GltfImport, MirroredNodeFlipsTangentHandednessForFileAndDerivedTangents) {
  for (const bool from_file : {true, false}) {
    GltfBuilder b;
    b.single(normal_mapped_quad(b, from_file), {{"scale", {-1, 1, 1}}});
    const Scene scene = load_ok(b);
    for (const glm::vec4& t : scene.tangents) {
      expect_near(glm::vec3(t), {-1, 0, 0});
      EXPECT_EQ(t.w, -1.0f) << (from_file ? "file tangents" : "derived tangents");
    }
  }
}

TEST_F(GltfImport, FirstPerspectiveCameraIsTakenWithItsWorldTransform) {
  GltfBuilder b;
  b.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}}}}});
  const double s = std::sqrt(0.5);
  const int camera = b.node({{"camera", 0}, {"translation", {1, 2, 3}}, {"rotation", {0, s, 0, s}}});
  b.scene({b.node({{"mesh", b.mesh(json::array({triangle(b)}))}}), camera});
  const Scene scene = load_ok(b);
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_NEAR(glm::distance(scene.camera->position, glm::dvec3(1, 2, 3)), 0.0, 1e-9);
  EXPECT_NEAR(glm::distance(scene.camera->target, glm::dvec3(0, 2, 3)), 0.0, 1e-9);  // -Z turned 90° about +Y
  EXPECT_NEAR(glm::distance(scene.camera->up, glm::dvec3(0, 1, 0)), 0.0, 1e-9);
  EXPECT_NEAR(scene.camera->yfov_deg, 0.8 * 180.0 / std::numbers::pi, 1e-9);
}

TEST_F(GltfImport, UnknownRequiredExtensionsAreAllListed) {
  GltfBuilder b;
  b.single(triangle(b));
  b.doc["extensionsRequired"] = json::array({"EXT_foo", "KHR_texture_transform", "EXT_bar"});
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::Unsupported);
  EXPECT_NE(scene.error().message.find("EXT_foo, EXT_bar"), std::string::npos) << scene.error().message;
  EXPECT_EQ(scene.error().message.find("KHR_texture_transform"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, TriangleLimitIsEnforced) {
  GltfBuilder b;
  json primitive = triangle(b, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0, 1, 2, 0});
  b.single(primitive);
  SceneLimits limits;
  limits.max_triangles = 1;
  auto scene = load(b, limits);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::LimitExceeded);
  EXPECT_NE(scene.error().message.find("max_triangles = 1"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, FileSizeLimitIsEnforced) {
  GltfBuilder b;
  b.single(triangle(b));
  SceneLimits limits;
  limits.max_file_bytes = 64;
  auto scene = load(b, limits);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::LimitExceeded);
  EXPECT_NE(scene.error().message.find("max_file_bytes"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, MissingFileIsNotFound) {
  auto scene = pem::import_gltf(dir_ / "absent.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::NotFound);
}

TEST_F(GltfImport, MissingExternalBufferIsNotFoundNamingTheUri) {
  GltfBuilder b;
  b.single(triangle(b));
  b.write(dir_ / "model" / "scene.gltf");
  b.doc["buffers"][0]["uri"] = "absent.bin";
  std::ofstream(dir_ / "model" / "scene.gltf") << b.doc.dump();
  auto scene = pem::import_gltf(dir_ / "model" / "scene.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::NotFound);
  EXPECT_NE(scene.error().message.find("absent.bin"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, MalformedJsonIsInvalidArgument) {
  std::ofstream(dir_ / "broken.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [";
  auto scene = pem::import_gltf(dir_ / "broken.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_FALSE(scene.error().message.empty());
}

TEST_F(GltfImport, TruncatedGlbIsInvalidArgument) {
  const char bytes[] = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 100, 0, 0, 0, 50, 0, 0, 0, 'J', 'S', 'O', 'N', '{'};
  std::ofstream(dir_ / "broken.glb", std::ios::binary).write(bytes, sizeof(bytes));
  auto scene = pem::import_gltf(dir_ / "broken.glb");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("the header declares 100 bytes, the file has 21"), std::string::npos)
      << scene.error().message;
}

// URIs that leave the glTF file's folder. The files they name exist (one folder up), so a
// loader that followed them would succeed: the refusal must come first.
class GltfUriRefusal : public GltfImport, public ::testing::WithParamInterface<std::string> {};

TEST_P(GltfUriRefusal, BufferUriIsRefusedNamingIt) {
  GltfBuilder b;
  b.single(triangle(b));
  b.write(dir_ / "model" / "scene.gltf");
  std::ofstream(dir_ / "x.bin", std::ios::binary).write(reinterpret_cast<const char*>(b.bin.data()),
                                                        std::streamsize(b.bin.size()));
  b.doc["buffers"][0]["uri"] = GetParam();
  std::ofstream(dir_ / "model" / "scene.gltf") << b.doc.dump();
  auto scene = pem::import_gltf(dir_ / "model" / "scene.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("'" + GetParam() + "'"), std::string::npos) << scene.error().message;
}

INSTANTIATE_TEST_SUITE_P(GltfUriEscapes, GltfUriRefusal,
                         ::testing::Values("../x.bin", "/etc/passwd", "http://x/y.bin", "%2e%2e/x.bin",
                                           "sub/../../x.bin", "file:///etc/passwd"));

TEST_F(GltfImport, ImageUriLeavingTheFolderIsRefused) {
  GltfBuilder b;
  const std::vector<uint8_t> png = gradient_png();
  std::ofstream(dir_ / "secret.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size()));
  b.doc["images"] = json::array({{{"uri", "..%2Fsecret.png"}}});
  b.single(triangle(b));
  auto scene = load(b);
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("image 0"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, SymbolicLinkLeavingTheFolderIsRefused) {
  GltfBuilder b;
  b.single(triangle(b));
  b.write(dir_ / "model" / "scene.gltf");
  std::ofstream(dir_ / "outside.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(b.bin.data()), std::streamsize(b.bin.size()));
  fs::create_symlink(dir_ / "outside.bin", dir_ / "model" / "link.bin");
  b.doc["buffers"][0]["uri"] = "link.bin";
  std::ofstream(dir_ / "model" / "scene.gltf") << b.doc.dump();
  auto scene = pem::import_gltf(dir_ / "model" / "scene.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("'link.bin'"), std::string::npos) << scene.error().message;
}

TEST_F(GltfImport, ExternalBufferInsideTheFolderLoads) {
  GltfBuilder b;
  b.single(triangle(b));
  b.write(dir_ / "model" / "scene.gltf");
  fs::create_directories(dir_ / "model" / "data");
  std::ofstream(dir_ / "model" / "data" / "my mesh.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(b.bin.data()), std::streamsize(b.bin.size()));
  b.doc["buffers"][0]["uri"] = "data/my%20mesh.bin";
  std::ofstream(dir_ / "model" / "scene.gltf") << b.doc.dump();
  auto scene = pem::import_gltf(dir_ / "model" / "scene.gltf");
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  EXPECT_EQ(scene->triangle_count(), 1u);
}

TEST(GltfUriPolicy, PercentEncodedNameInsideTheFolderResolves) {
  auto path = pem::resolve_relative_uri("textures/my%20file.png");
  ASSERT_TRUE(path.ok()) << path.error().message;
  EXPECT_EQ(*path, fs::path("textures/my file.png"));
  EXPECT_TRUE(pem::resolve_relative_uri("a/../b.bin").ok());  // stays inside
}

// ---- The shipped sample scenes (../shared/assets/scenes) ----

fs::path scenes_dir() { return pem::testing::shared_dir() / "assets" / "scenes"; }

std::vector<fs::path> shipped_files() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(scenes_dir()))
    if (entry.path().extension() == ".gltf" || entry.path().extension() == ".glb") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

bool is_draco(const fs::path& file) { return file.string().find("Draco") != std::string::npos; }

Scene load_shipped(const std::string& relative) {
  auto scene = pem::import_gltf(scenes_dir() / relative);
  EXPECT_TRUE(scene.ok()) << relative << ": " << scene.error().message;
  return scene.ok() ? std::move(*scene) : Scene{};
}

// Triangle counts from the validator column of assets/README.md ("E0 W0, 12 tris"), keyed
// by path under scenes/; the two generated scenes state theirs in prose. The validator counts
// each mesh once, the scene each instance: TextureTransformTest's 12 nodes draw its 9
// two-triangle meshes (the marker meshes 6 and 7 three and two times), so 24, not 18.
std::map<std::string, size_t> documented_triangle_counts() {
  std::map<std::string, size_t> counts{{"SpherePlane/SpherePlane.gltf", 20482}, {"MirrorSphere/MirrorSphere.gltf", 20480}};
  std::ifstream readme(pem::testing::shared_dir() / "assets" / "README.md");
  const std::regex heading(R"(^### (\S+))"), row(R"(^\| `([^`]+)` \|.* (\d+) tris)");
  std::string model;
  for (std::string line; std::getline(readme, line);) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) model = m[1];
    else if (!model.empty() && std::regex_search(line, m, row)) counts[model + "/" + m[1].str()] = std::stoul(m[2]);
  }
  if (counts.count("TextureTransformTest/glTF/TextureTransformTest.gltf") != 0)
    counts["TextureTransformTest/glTF/TextureTransformTest.gltf"] = 24;
  return counts;
}

TEST(GltfSharedAssets, EveryFileWithoutDracoLoads) {
  PEM_REQUIRE_SHARED();
  size_t loaded = 0;
  for (const fs::path& file : shipped_files()) {
    if (is_draco(file)) continue;
    auto scene = pem::import_gltf(file);
    EXPECT_TRUE(scene.ok()) << file << ": " << scene.error().message;
    if (scene.ok()) {
      EXPECT_GT(scene->triangle_count(), 0u) << file;
    }
    ++loaded;
  }
  EXPECT_GE(loaded, 30u);
}

TEST(GltfSharedAssets, DracoFilesAreRefusedAsUnsupportedNamingTheExtension) {
  PEM_REQUIRE_SHARED();
  size_t refused = 0;
  for (const fs::path& file : shipped_files()) {
    if (!is_draco(file)) continue;
    auto scene = pem::import_gltf(file);
    ASSERT_FALSE(scene.ok()) << file;
    EXPECT_EQ(scene.error().code, ErrorCode::Unsupported) << file;
    EXPECT_NE(scene.error().message.find("KHR_draco_mesh_compression is not supported"), std::string::npos)
        << scene.error().message;
    ++refused;
  }
  EXPECT_EQ(refused, 2u);
}

TEST(GltfSharedAssets, TriangleCountsMatchTheValidator) {
  PEM_REQUIRE_SHARED();
  const auto counts = documented_triangle_counts();
  EXPECT_GE(counts.size(), 30u);
  EXPECT_EQ(counts.at("DamagedHelmet/glTF/DamagedHelmet.gltf"), 15452u);  // the table was parsed
  for (const auto& [relative, expected] : counts) {
    if (is_draco(relative)) continue;
    const Scene scene = load_shipped(relative);
    EXPECT_EQ(scene.triangle_count(), expected) << relative;
  }
}

TEST(GltfSharedAssets, SparseAccessorValuesReplaceTheBaseVertices) {
  PEM_REQUIRE_SHARED();
  for (const char* file : {"SimpleSparseAccessor/glTF/SimpleSparseAccessor.gltf",
                           "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf"}) {
    const Scene scene = load_shipped(file);
    // Flat normals de-index the mesh, so look the vertices up by position.
    const auto has = [&](glm::vec3 p) {
      return std::find(scene.positions.begin(), scene.positions.end(), p) != scene.positions.end();
    };
    EXPECT_TRUE(has({1, 2, 0})) << file;  // vertex 8 was (1, 1, 0)
    EXPECT_TRUE(has({3, 3, 0})) << file;  // vertex 10 was (3, 1, 0)
    EXPECT_TRUE(has({5, 4, 0})) << file;  // vertex 12 was (5, 1, 0)
    EXPECT_FALSE(has({1, 1, 0})) << file;
    EXPECT_FLOAT_EQ(scene.bounds.max.y, 4.0f) << file;
  }
}

TEST(GltfSharedAssets, BoxInterleavedEqualsBox) {
  PEM_REQUIRE_SHARED();
  const Scene box = load_shipped("Box/glTF/Box.gltf");
  const Scene interleaved = load_shipped("BoxInterleaved/glTF/BoxInterleaved.gltf");
  ASSERT_EQ(box.triangle_count(), interleaved.triangle_count());
  for (size_t i = 0; i < box.indices.size(); ++i) {
    EXPECT_EQ(box.positions[box.indices[i]], interleaved.positions[interleaved.indices[i]]) << i;
    EXPECT_EQ(box.normals[box.indices[i]], interleaved.normals[interleaved.indices[i]]) << i;
  }
}

TEST(GltfSharedAssets, GlbEmbeddedAndSeparateFilesGiveTheSameBox) {
  PEM_REQUIRE_SHARED();
  const Scene separate = load_shipped("Box/glTF/Box.gltf");
  for (const char* file : {"Box/glTF-Binary/Box.glb", "Box/glTF-Embedded/Box.gltf"}) {
    const Scene other = load_shipped(file);
    EXPECT_EQ(other.positions, separate.positions) << file;
    EXPECT_EQ(other.indices, separate.indices) << file;
  }
}

TEST(GltfSharedAssets, TriangleWithoutIndicesGivesOneTriangle) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("TriangleWithoutIndices/glTF/TriangleWithoutIndices.gltf");
  EXPECT_EQ(scene.triangle_count(), 1u);
  expect_near(scene.normals[scene.indices[0]], {0, 0, 1});
}

TEST(GltfSharedAssets, TextureTransformTestParsesOffsetRotationAndScale) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("TextureTransformTest/glTF/TextureTransformTest.gltf");
  const auto transform_of = [&](const std::string& name) {
    for (const pem::Material& m : scene.materials)
      if (m.name == name) return m.base_color_texture.uv_transform;
    ADD_FAILURE() << "no material " << name;
    return glm::mat3(1.0f);
  };
  const auto origin = [](const glm::mat3& m) { return glm::vec2(m * glm::vec3(0, 0, 1)); };
  EXPECT_EQ(origin(transform_of("Offset U")), glm::vec2(0.5f, 0.0f));
  EXPECT_EQ(origin(transform_of("Offset V")), glm::vec2(0.0f, 0.5f));
  const float angle = 0.39269908169872414f;
  const glm::vec2 u_axis = glm::vec2(transform_of("Rotation") * glm::vec3(1, 0, 0));
  EXPECT_NEAR(u_axis.x, std::cos(angle), 1e-6f);
  EXPECT_NEAR(u_axis.y, -std::sin(angle), 1e-6f);
  EXPECT_EQ(glm::vec2(transform_of("Scale") * glm::vec3(1, 1, 1)), glm::vec2(1.5f, 1.5f));
  EXPECT_EQ(transform_of("Correct"), glm::mat3(1.0f));
}

TEST(GltfSharedAssets, UnlitTestHasUnlitMaterials) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("UnlitTest/glTF-Binary/UnlitTest.glb");
  ASSERT_FALSE(scene.materials.empty());
  for (const pem::Material& m : scene.materials) EXPECT_TRUE(m.unlit) << m.name;
}

TEST(GltfSharedAssets, DamagedHelmetDecodesItsFourUsedTexturesAndDerivesTangents) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("DamagedHelmet/glTF/DamagedHelmet.gltf");
  ASSERT_EQ(scene.textures.size(), 4u);  // the occlusion map is ignored, so never decoded
  const pem::Material& m = scene.materials.at(0);
  ASSERT_TRUE(m.normal_texture.valid());
  EXPECT_TRUE(scene.textures[size_t(m.base_color_texture.texture)].srgb);
  EXPECT_TRUE(scene.textures[size_t(m.emissive_texture.texture)].srgb);
  EXPECT_FALSE(scene.textures[size_t(m.normal_texture.texture)].srgb);
  EXPECT_FALSE(scene.textures[size_t(m.metallic_roughness_texture.texture)].srgb);
  EXPECT_EQ(scene.textures[0].width, 2048u);
  for (size_t v = 0; v < scene.vertex_count(); ++v) {
    const glm::vec3 t(scene.tangents[v]);
    ASSERT_NEAR(glm::length(t), 1.0f, 1e-4f) << v;
    ASSERT_NEAR(glm::dot(t, scene.normals[v]), 0.0f, 1e-4f) << v;
    ASSERT_EQ(std::abs(scene.tangents[v].w), 1.0f) << v;
  }
}

TEST(GltfSharedAssets, MultiUvTestUsesTexcoord1AndKeepsBothUvSets) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("MultiUVTest/glTF/MultiUVTest.gltf");
  bool uses_uv1 = false;
  for (const pem::Material& m : scene.materials)
    uses_uv1 = uses_uv1 || (m.emissive_texture.valid() && m.emissive_texture.texcoord == 1) ||
               (m.base_color_texture.valid() && m.base_color_texture.texcoord == 1);
  EXPECT_TRUE(uses_uv1);
  EXPECT_NE(scene.uv0, scene.uv1);
}

TEST(GltfSharedAssets, MultiUvTestCameraFollowsItsParentNode) {
  PEM_REQUIRE_SHARED();
  const Scene scene = load_shipped("MultiUVTest/glTF/MultiUVTest.gltf");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_NEAR(glm::distance(scene.camera->position, glm::dvec3(7.481131553649902, 5.34366512298584, 6.5076398849487305)),
              0.0, 1e-9);
  EXPECT_NEAR(scene.camera->yfov_deg, 0.5033799372418416 * 180.0 / std::numbers::pi, 1e-9);
  // Blender's camera looks back at the cube near the origin.
  const glm::dvec3 forward = scene.camera->target - scene.camera->position;
  EXPECT_LT(glm::dot(forward, scene.camera->position), 0.0);
}

}  // namespace
