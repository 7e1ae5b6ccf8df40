// Inputs the fuzz targets (fuzz/) found crashing, kept as tests of the fix.
#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "image/image_io.hpp"
#include "image/memory_reader.hpp"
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
// failing, seconds of CPU per file (found as a fuzz_probe timeout). Its channel list is
// damaged too, and that is found first; ImageMemory tests the attribute alone.
TEST(FuzzRegressions, AnExrAttributeDeclaringMoreBytesThanTheFileIsRefusedBeforeDecoding) {
  auto probe = pem::read_probe(kData / "exr-attribute-past-file.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("channel 'G' is sampled every 268435457 x 1 pixels"), std::string::npos)
      << probe.error().message;
}

// The same through an attribute name longer than OpenEXR's 31 characters, which the
// decoder reads anyway: every name up to 255 characters is checked.
TEST(FuzzRegressions, AnExrAttributeWithALongNameDeclaringMoreBytesThanTheFileIsRefused) {
  auto probe = pem::read_probe(kData / "exr-long-name-attribute-past-file.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("but only"), std::string::npos) << probe.error().message;
}

// A channel sampled every -255 x 255 pixels made the decoder allocate gigabytes.
TEST(FuzzRegressions, AnExrWithASubsampledChannelIsRefusedNamingIt) {
  auto probe = pem::read_probe(kData / "exr-subsampled-channel.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("channel 'R' is sampled every -255 x 255 pixels"), std::string::npos)
      << probe.error().message;
}

// A box2i declared 10 bytes long: the decoder reads 16 anyway, the rest of the header
// shifts into garbage names and sizes, and gigabytes were allocated. The name's stray byte
// is shown as '?', so the message stays valid UTF-8.
TEST(FuzzRegressions, AnExrFixedSizeAttributeDeclaringAnotherSizeIsRefused) {
  auto probe = pem::read_probe(kData / "exr-short-box2i.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("attribute 'di?playWindow' of type box2i declares 10 bytes, not 16"),
            std::string::npos)
      << probe.error().message;
}

// A chunk table whose offsets lie before the file's start: OpenImageIO's memory reader
// checked a read's end as offset + size, which wrapped, and copied from before its buffer
// (a heap overflow ASan found in fuzz_probe). Reads outside the bytes now read nothing.
TEST(FuzzRegressions, AnExrWhoseChunkOffsetsLieOutsideTheFileIsRefused) {
  auto probe = pem::read_probe(kData / "exr-chunk-offset-outside-file.exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("Unexpected end of file"), std::string::npos) << probe.error().message;
}

TEST(MemoryReader, ReadsOutsideTheBytesReadNothingAndReadsAcrossTheEndStopAtIt) {
  const std::array<uint8_t, 4> bytes{1, 2, 3, 4};
  pem::MemoryReader reader(bytes);
  std::array<uint8_t, 8> out{};
  EXPECT_EQ(reader.pread(out.data(), 1, -1), 0u);
  EXPECT_EQ(reader.pread(out.data(), 1, 4), 0u);
  EXPECT_EQ(reader.pread(out.data(), 1, std::numeric_limits<int64_t>::max()), 0u);
  EXPECT_EQ(reader.pread(out.data(), std::numeric_limits<size_t>::max(), 1), 3u);
  EXPECT_EQ(out[0], 2);
  EXPECT_EQ(out[2], 4);
  ASSERT_TRUE(reader.seek(3));
  EXPECT_EQ(reader.read(out.data(), 8), 1u);
  EXPECT_EQ(out[0], 4);
  EXPECT_EQ(reader.read(out.data(), 8), 0u);
  ASSERT_TRUE(reader.seek(-2));
  EXPECT_EQ(reader.read(out.data(), 8), 0u);
}

}  // namespace
