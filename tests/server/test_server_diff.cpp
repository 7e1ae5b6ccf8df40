#include <nlohmann/json.hpp>

#include "image/image_io.hpp"
#include "server_fixture.hpp"
#include "server_inputs.hpp"

namespace pem::testing {
namespace {

class ServerDiff : public ServerTest {
 protected:
  void SetUp() override {
    ServerTest::SetUp();
    start();
  }
};

std::string png_of(const Image& image) {
  EncodeOptions png;
  png.format = ImageFormat::Png;
  return bytes_of(*encode_image(image, png));
}

Image grey(uint32_t w, uint32_t h, float v) { return Image::make(w, h, 3, v); }

httplib::MultipartFormDataItems pair(const std::string& test, const std::string& reference) {
  return {{"test", test, "test.png", "image/png"}, {"reference", reference, "reference.png", "image/png"}};
}

TEST_F(ServerDiff, IdenticalImagesPassWithZeroError) {
  const std::string a = png_of(grey(32, 24, 0.5f));
  auto r = client().Post("/v1/diff", pair(a, a));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto j = body_json(r);
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_FALSE(j.contains("heatmap"));
}

TEST_F(ServerDiff, ADifferentImageFailsAndTheHeatmapComesAsAPngDataUri) {
  auto r = client().Post("/v1/diff?heatmap=true", pair(png_of(grey(32, 24, 0.9f)), png_of(grey(32, 24, 0.1f))));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto j = body_json(r);
  EXPECT_EQ(j["verdict"], "fail");
  ASSERT_TRUE(j["heatmap"].is_string());
  EXPECT_EQ(j["heatmap"].get<std::string>().rfind("data:image/png;base64,iVBORw0KGgo", 0), 0u);
}

TEST_F(ServerDiff, ThresholdsFromAPartDecideTheVerdict) {
  auto items = pair(png_of(grey(32, 24, 0.6f)), png_of(grey(32, 24, 0.5f)));
  items.push_back({"thresholds", R"({"fail": 1.0, "warn": 0.0, "percentiles": []})", "", "application/json"});
  auto r = client().Post("/v1/diff", items);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body_json(r)["verdict"], "warn");
}

TEST_F(ServerDiff, ImagesOfDifferentSizesAre422) {
  auto r = client().Post("/v1/diff", pair(png_of(grey(32, 24, 0.5f)), png_of(grey(24, 32, 0.5f))));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
}

TEST_F(ServerDiff, AnUndecodablePartIs422NamingIt) {
  auto r = client().Post("/v1/diff", pair("not an image", png_of(grey(8, 8, 0.5f))));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_NE(body_json(r)["detail"].get<std::string>().find("part \"test\""), std::string::npos) << r->body;
}

TEST_F(ServerDiff, AMissingPartOrBadThresholdsAre400) {
  httplib::MultipartFormDataItems one{{"test", png_of(grey(8, 8, 0.5f)), "t.png", "image/png"}};
  auto r = client().Post("/v1/diff", one);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  auto items = pair(png_of(grey(8, 8, 0.5f)), png_of(grey(8, 8, 0.5f)));
  items.push_back({"thresholds", R"({"fial": 1})", "", "application/json"});
  r = client().Post("/v1/diff", items);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_NE(r->body.find("fial"), std::string::npos) << r->body;
}

TEST_F(ServerDiff, AJsonBodyIs415) {
  auto r = client().Post("/v1/diff", "{}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 415);
}

}  // namespace
}  // namespace pem::testing
