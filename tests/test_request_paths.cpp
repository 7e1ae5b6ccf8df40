#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "render_request.hpp"

namespace {

namespace fs = std::filesystem;

// root/scenes/box.glb and root/probes/sky.hdr, a file beside root, and a link inside root
// that leads to it.
class ConfinedPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pem-confined-" + std::to_string(getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    root_ = dir_ / "root";
    fs::create_directories(root_ / "scenes");
    fs::create_directories(root_ / "probes");
    std::ofstream(root_ / "scenes" / "box.glb") << "x";
    std::ofstream(root_ / "probes" / "sky.hdr") << "x";
    std::ofstream(dir_ / "secret.hdr") << "x";
    fs::create_symlink(dir_ / "secret.hdr", root_ / "probes" / "link.hdr");
  }
  void TearDown() override { fs::remove_all(dir_); }

  pem::Expected<pem::api::RenderRequest> resolve(const std::string& scene, const std::string& probe) {
    pem::api::RenderRequest r;
    r.scene = scene;
    r.probe = probe;
    return pem::api::resolve_paths_within(r, root_, root_);
  }

  fs::path dir_, root_;
};

TEST_F(ConfinedPaths, RelativePathsUnderTheRootResolveToTheirFiles) {
  const auto r = resolve("scenes/box.glb", "probes/../probes/sky.hdr");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(fs::path(r->scene), fs::canonical(root_ / "scenes" / "box.glb"));
  EXPECT_EQ(fs::path(r->probe), fs::canonical(root_ / "probes" / "sky.hdr"));
}

TEST_F(ConfinedPaths, DefaultStaysBuiltIn) {
  const auto r = resolve("default", "default");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->scene, "default");
  EXPECT_EQ(r->probe, "default");
}

TEST_F(ConfinedPaths, DotDotOutOfTheRootIsRefusedNamingTheField) {
  const auto r = resolve("../secret.hdr", "default");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("request.scene"), std::string::npos) << r.error().message;
}

TEST_F(ConfinedPaths, AbsolutePathOutsideTheRootIsRefusedNamingTheField) {
  const auto r = resolve("default", (dir_ / "secret.hdr").string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("request.probe"), std::string::npos) << r.error().message;
}

TEST_F(ConfinedPaths, AbsolutePathInsideTheRootIsAccepted) {
  const auto r = resolve((root_ / "scenes" / "box.glb").string(), "default");
  EXPECT_TRUE(r.ok()) << r.error().message;
}

TEST_F(ConfinedPaths, SymlinkLeadingOutOfTheRootIsRefused) {
  const auto r = resolve("default", "probes/link.hdr");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("request.probe"), std::string::npos) << r.error().message;
}

TEST_F(ConfinedPaths, RootSpelledWithASymlinkStillConfines) {
  fs::create_directory_symlink(root_, dir_ / "alias");
  pem::api::RenderRequest r;
  r.scene = "scenes/box.glb";
  r.probe = "../secret.hdr";
  const auto resolved = pem::api::resolve_paths_within(r, dir_ / "alias", dir_ / "alias");
  ASSERT_FALSE(resolved.ok());
  EXPECT_NE(resolved.error().message.find("request.probe"), std::string::npos) << resolved.error().message;
}

}  // namespace
