// Manifests: JSON Lines or an array of render requests with an output each, parsed by
// the one request parser; any bad item makes the manifest bad, naming where and what.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "batch_manifest.hpp"

namespace {

namespace fs = std::filesystem;
using pem::api::parse_batch_manifest;

const fs::path kFolder = "/data/batch";

std::string error_of(const std::string& manifest) {
  const auto items = parse_batch_manifest(manifest, kFolder);
  EXPECT_FALSE(items.ok());
  return items.ok() ? "" : items.error().message;
}

TEST(BatchManifest, JsonLinesGiveOneItemPerLineLabelledByItsLine) {
  const auto items = parse_batch_manifest("{\"output\": \"a.png\"}\n\n{\"output\": \"b.png\", \"width\": 64}\n", kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  ASSERT_EQ(items->size(), 2u);
  EXPECT_EQ((*items)[0].label, "line 1");
  EXPECT_EQ((*items)[1].label, "line 3");
  EXPECT_EQ((*items)[1].index, 1u);
  EXPECT_EQ((*items)[1].request.width, 64u);
}

TEST(BatchManifest, AJsonArrayGivesOneItemPerElementLabelledByItsIndex) {
  const auto items = parse_batch_manifest("  [{\"output\": \"a.png\"}, {\"output\": \"b.exr\"}]", kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  ASSERT_EQ(items->size(), 2u);
  EXPECT_EQ((*items)[1].label, "item 1");
  EXPECT_EQ((*items)[1].request.output.format, pem::ImageFormat::Exr);
}

TEST(BatchManifest, RelativePathsResolveAgainstTheManifestFolder) {
  const auto items = parse_batch_manifest(
      "{\"scene\": \"scenes/a.glb\", \"probe\": \"/probes/p.hdr\", \"output\": \"out/a.png\"}", kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  EXPECT_EQ((*items)[0].request.scene, "/data/batch/scenes/a.glb");
  EXPECT_EQ((*items)[0].request.probe, "/probes/p.hdr");
  EXPECT_EQ((*items)[0].output, fs::path("/data/batch/out/a.png"));
}

TEST(BatchManifest, ABadFieldNamesTheLineAndTheField) {
  const std::string message = error_of("{\"output\": \"a.png\"}\n{\"output\": \"b.png\", \"width\": 0}\n");
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;
  EXPECT_NE(message.find("request.width"), std::string::npos) << message;
}

TEST(BatchManifest, ALineThatIsNotJsonNamesTheLine) {
  EXPECT_NE(error_of("{\"output\": \"a.png\"}\n{\"output\": \n").find("line 2: not valid JSON"), std::string::npos);
}

TEST(BatchManifest, ABadArrayElementNamesItsIndex) {
  const std::string message = error_of("[{\"output\": \"a.png\"}, {\"output\": \"b.png\", \"quality\": \"best\"}]");
  EXPECT_NE(message.find("item 1"), std::string::npos) << message;
  EXPECT_NE(message.find("request.quality"), std::string::npos) << message;
}

TEST(BatchManifest, AnItemWithoutAnOutputIsBad) {
  EXPECT_NE(error_of("{\"width\": 64}").find("item.output: is required"), std::string::npos);
}

TEST(BatchManifest, AnOutputThatIsNeitherPngNorExrIsBad) {
  EXPECT_NE(error_of("{\"output\": \"a.jpg\"}").find("item.output"), std::string::npos);
}

TEST(BatchManifest, AnOutputObjectCarriesTheOutputOptions) {
  const auto items = parse_batch_manifest("{\"output\": {\"path\": \"a.png\", \"exposure\": 2, \"bit_depth\": 16}}", kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  EXPECT_EQ((*items)[0].output, fs::path("/data/batch/a.png"));
  EXPECT_EQ((*items)[0].request.output.display.exposure, 2.0f);
  EXPECT_EQ((*items)[0].request.output.bit_depth, 16);
}

TEST(BatchManifest, AFormatThatDisagreesWithTheExtensionIsBad) {
  EXPECT_NE(error_of("{\"output\": {\"path\": \"a.png\", \"format\": \"exr\"}}").find("item.output.format"),
            std::string::npos);
}

TEST(BatchManifest, AnUnknownFormatIsNamedByTheRequestParser) {
  EXPECT_NE(error_of("{\"output\": {\"path\": \"a.png\", \"format\": \"jpg\"}}").find("request.output.format"),
            std::string::npos);
}

TEST(BatchManifest, AViewIsReadAndAnUnknownOneIsBad) {
  const auto items = parse_batch_manifest("{\"output\": \"a.png\", \"view\": \"top\"}", kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  EXPECT_EQ((*items)[0].view, pem::api::NamedView::Top);
  EXPECT_NE(error_of("{\"output\": \"a.png\", \"view\": \"underneath\"}").find("item.view"), std::string::npos);
}

TEST(BatchManifest, AViewWithACameraIsBad) {
  EXPECT_NE(error_of("{\"output\": \"a.png\", \"view\": \"top\", \"camera\": {\"position\": [0, 0, 5], "
                     "\"target\": [0, 0, 0]}}")
                .find("item.view: cannot be given with a camera"),
            std::string::npos);
}

TEST(BatchManifest, TwoItemsWritingOneFileMakeTheManifestBad) {
  const std::string message = error_of("{\"output\": \"a.png\"}\n{\"output\": \"./a.png\", \"width\": 64}\n");
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;
  EXPECT_NE(message.find("line 1's"), std::string::npos) << message;
}

TEST(BatchManifest, TheRequestHashFollowsTheRequestAndNotTheOutputsName) {
  const auto items = parse_batch_manifest(
      "{\"output\": \"a.png\", \"width\": 64}\n{\"output\": \"b.png\", \"width\": 64}\n"
      "{\"output\": \"c.png\", \"width\": 65}\n{\"output\": {\"path\": \"d.png\", \"exposure\": 2}, \"width\": 64}\n"
      "{\"output\": \"e.png\", \"width\": 64, \"view\": \"top\"}\n",
      kFolder);
  ASSERT_TRUE(items.ok()) << items.error().message;
  EXPECT_EQ((*items)[0].request_hash, (*items)[1].request_hash);
  for (size_t i : {2u, 3u, 4u}) EXPECT_NE((*items)[0].request_hash, (*items)[i].request_hash) << i;
}

TEST(BatchManifest, AnEmptyManifestHasNoItems) {
  const auto items = parse_batch_manifest("\n\n", kFolder);
  ASSERT_TRUE(items.ok());
  EXPECT_TRUE(items->empty());
}

}  // namespace
