// Why image_io.cpp reads Radiance .hdr itself instead of through OpenImageIO: OIIO 2.4
// refuses a header without the "#?RADIANCE" line and reads "+Y" (bottom-up) files upside
// down. These tests call OIIO directly and expect both faults; when an upgrade fixes them
// they fail, and the reader can be reconsidered.
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "image/image_io.hpp"

namespace {

namespace fs = std::filesystem;

// Two 2-texel scanlines: the first in the file red (1, 0, 0), the second green (0, 1, 0).
std::string red_then_green(const std::string& header) {
  std::string bytes = header;
  for (const char* texel : {"\x80\x00\x00\x81", "\x80\x00\x00\x81", "\x00\x80\x00\x81", "\x00\x80\x00\x81"})
    bytes.append(texel, 4);
  return bytes;
}

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path path = fs::temp_directory_path() / ("pem-oiio-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  return path;
}

TEST(OpenImageIoRgbe, RefusesAFormatOnlyHeaderOurReaderAccepts) {
  const fs::path path = write("format-only.hdr", red_then_green("FORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n"));
  auto input = OIIO::ImageInput::open(path.string());
  EXPECT_EQ(input, nullptr) << "OpenImageIO now reads a FORMAT-only header: is our RGBE reader still needed?";
  EXPECT_TRUE(pem::read_probe(path).ok());
  fs::remove(path);
}

TEST(OpenImageIoRgbe, ReadsABottomUpFileUpsideDown) {
  const fs::path path = write("bottom-up.hdr", red_then_green("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+Y 2 +X 2\n"));
  auto input = OIIO::ImageInput::open(path.string());
  ASSERT_NE(input, nullptr) << OIIO::geterror();
  std::vector<float> pixels(2 * 2 * 3);
  ASSERT_TRUE(input->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, pixels.data())) << input->geterror();
  // +Y: the file's first scanline is the image's bottom row, so the top row is green.
  EXPECT_GT(pixels[0], 0.5f) << "OpenImageIO now honours +Y: is our RGBE reader still needed?";
  EXPECT_EQ(pixels[1], 0.0f);
  const auto ours = pem::read_probe(path);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  EXPECT_EQ(ours->image.pixels[0], 0.0f);
  EXPECT_EQ(ours->image.pixels[1], 1.0f);
  fs::remove(path);
}

}  // namespace
