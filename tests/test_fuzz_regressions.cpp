// Inputs the fuzz targets (fuzz/) found crashing, kept as tests of the fix.
#include <filesystem>

#include <gtest/gtest.h>

#include "scene/gltf_import.hpp"

namespace {

const std::filesystem::path kData = std::filesystem::path(PEM_SOURCE_DIR) / "tests" / "data" / "fuzz";

// tinygltf copied the BIN chunk by the header's total length (147712 bytes in a 583-byte
// file): a heap overflow. The container is now checked before tinygltf reads it.
TEST(FuzzRegressions, AGlbWhoseHeaderDeclaresMoreBytesThanTheFileIsRefused) {
  auto scene = pem::import_gltf(kData / "glb-length-past-file.glb");
  ASSERT_FALSE(scene.ok());
  EXPECT_EQ(scene.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(scene.error().message.find("the header declares"), std::string::npos) << scene.error().message;
}

}  // namespace
