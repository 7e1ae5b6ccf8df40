#include <fstream>
#include <sstream>

#include "server_fixture.hpp"
#include "server_inputs.hpp"
#include "shared_assets.hpp"

namespace pem::testing {
namespace {

class ServerScenes : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    start();
  }
};

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(ServerScenes, AMultipartGltfWithItsBufferIsStored) {
  auto r = client().Post("/v1/scenes", two_quads_parts());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  const auto j = body_json(r);
  EXPECT_EQ(j["triangles"], 4);
  EXPECT_EQ(j["bounds"]["max"][1], 1.0);
  EXPECT_EQ(j["bounds"]["min"][0], -2.0);
  EXPECT_TRUE(j["extensions_used"].is_array());
  EXPECT_EQ(r->get_header_value("Location"), "/v1/scenes/" + j["id"].get<std::string>());
}

TEST_F(ServerScenes, TheSamePartsGetTheSameIdWith200) {
  auto first = client().Post("/v1/scenes", two_quads_parts());
  auto second = client().Post("/v1/scenes", two_quads_parts());
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->status, 201);
  EXPECT_EQ(second->status, 200);
  EXPECT_EQ(body_json(first)["id"], body_json(second)["id"]);
}

TEST_F(ServerScenes, AGlbBodyIsStored) {
  PEM_REQUIRE_SHARED();
  auto r = client().Post("/v1/scenes", file_bytes(shared_dir() / "assets/scenes/Box/glTF-Binary/Box.glb"),
                         "model/gltf-binary");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(body_json(r)["triangles"], 12);
}

TEST_F(ServerScenes, ASelfContainedGltfBodyIsStored) {
  PEM_REQUIRE_SHARED();
  auto r = client().Post("/v1/scenes", file_bytes(shared_dir() / "assets/scenes/Box/glTF-Embedded/Box.gltf"),
                         "model/gltf+json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(body_json(r)["triangles"], 12);
}

TEST_F(ServerScenes, AUriLeavingTheUploadIsRefused) {
  auto r = client().Post("/v1/scenes", two_quads_parts("../x.bin"));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("../x.bin"), std::string::npos) << r->body;
}

TEST_F(ServerScenes, AnAbsolutePathIsRefused) {
  httplib::MultipartFormDataItems parts{{"scene.gltf", two_quads_gltf("/etc/passwd"), "scene.gltf", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("/etc/passwd"), std::string::npos) << r->body;
}

TEST_F(ServerScenes, AFileUriIsRefused) {
  httplib::MultipartFormDataItems parts{{"scene.gltf", two_quads_gltf("file:///etc/passwd"), "scene.gltf", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
}

TEST_F(ServerScenes, APartTheGltfNamesButTheUploadLacksIs422) {
  httplib::MultipartFormDataItems parts{{"scene.gltf", two_quads_gltf(), "scene.gltf", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("quads.bin"), std::string::npos) << r->body;
}

TEST_F(ServerScenes, APartNamedOutsideTheSceneIsRefused) {
  httplib::MultipartFormDataItems parts{{"scene.gltf", two_quads_gltf(), "scene.gltf", ""},
                                        {"../quads.bin", two_quads_bin(), "quads.bin", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("../quads.bin"), std::string::npos) << r->body;
}

TEST_F(ServerScenes, MalformedJsonIs422WithTheParsersReason) {
  auto r = client().Post("/v1/scenes", std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": ["),
                         "model/gltf+json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_FALSE(body_json(r)["detail"].get<std::string>().empty());
}

TEST_F(ServerScenes, ARequiredExtensionMissingIs422NamingIt) {
  auto doc = nlohmann::json::parse(two_quads_gltf());
  doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  httplib::MultipartFormDataItems parts{{"scene.gltf", doc.dump(), "scene.gltf", ""},
                                        {"quads.bin", two_quads_bin(), "quads.bin", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("KHR_draco_mesh_compression"), std::string::npos);
}

TEST_F(ServerScenes, AnAccessorPastItsBufferIs422) {
  auto doc = nlohmann::json::parse(two_quads_gltf());
  doc["accessors"][0]["count"] = 800;
  httplib::MultipartFormDataItems parts{{"scene.gltf", doc.dump(), "scene.gltf", ""},
                                        {"quads.bin", two_quads_bin(), "quads.bin", ""}};
  auto r = client().Post("/v1/scenes", parts);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
}

TEST_F(ServerScenes, AWrongMediaTypeIs415) {
  auto r = client().Post("/v1/scenes", two_quads_gltf(), "text/plain");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
}

TEST_F(ServerScenes, DeleteForgetsTheScene) {
  const std::string id = body_json(client().Post("/v1/scenes", two_quads_parts()))["id"];
  auto deleted = client().Delete("/v1/scenes/" + id);
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->status, 204);
  auto r = client().Get("/v1/scenes/" + id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
}

// The page orbits from `view`: naming it as the camera must change nothing in the image.
TEST_F(ServerScenes, TheViewIsTheCameraARequestWithoutOneRendersFrom) {
  const std::string uploaded = body_json(client().Post("/v1/scenes", two_quads_parts()))["id"];
  for (const std::string& id : {std::string("default"), uploaded}) {
    const auto scene = body_json(client().Get("/v1/scenes/" + id));
    ASSERT_TRUE(scene.contains("view")) << id;
    nlohmann::json request{{"scene", id}, {"width", 32}, {"height", 32}, {"quality", "draft"}};
    auto without = client().Post("/v1/renders", request.dump(), "application/json");
    request["camera"] = scene["view"];
    auto with = client().Post("/v1/renders", request.dump(), "application/json");
    ASSERT_TRUE(without && with);
    ASSERT_EQ(with->status, 200) << with->body;
    EXPECT_NE(with->get_header_value("ETag"), without->get_header_value("ETag"));
    EXPECT_TRUE(with->body == without->body) << id << ": the images differ";
  }
}

class ServerSceneLimits : public ServerTest {};

TEST_F(ServerSceneLimits, MoreTrianglesThanTheLimitIs413) {
  server::ServiceOptions options;
  options.limits.scene_triangles = 3;
  start(options);
  auto r = client().Post("/v1/scenes", two_quads_parts());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

}  // namespace
}  // namespace pem::testing
