// Inputs the fuzz targets (fuzz/) found crashing, kept as tests of the fix.
#include <filesystem>

#include <gtest/gtest.h>

#include "image/image_io.hpp"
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

// A 344-byte OpenEXR whose attribute declares 1.7 GB: the decoder allocated it before
// failing, seconds of CPU per file (found as a fuzz_probe timeout).
TEST(FuzzRegressions, AnExrAttributeDeclaringMoreBytesThanTheFileIsRefusedBeforeDecoding) {
  auto probe = pem::read_probe(kData / "exr-attribute-past-file.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("but only"), std::string::npos) << probe.error().message;
}

}  // namespace
