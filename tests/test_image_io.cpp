#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "image/image_io.hpp"
#include "probe/equirect.hpp"

namespace {

namespace fs = std::filesystem;
using pem::EncodeOptions;
using pem::ErrorCode;
using pem::Image;
using pem::ImageFormat;

// Float values an EXR must keep bit for bit: large, tiny, denormal, negative, signed zero.
Image awkward_floats() {
  Image image = Image::make(4, 2, 3);
  image.pixels = {1.6e5f, 1e-30f, 1e-40f, -2.5f, 0.0f, -0.0f, std::numeric_limits<float>::denorm_min(),
                  std::numeric_limits<float>::max(), 3.0e38f, 0.1f, 1.0f / 3.0f, -1e-38f,
                  65504.0f, 7.0e4f, 123456.789f, 1.0f, 0.5f, 0.25f,
                  std::numeric_limits<float>::min(), 2.0f, 1e-45f, -7.75f, 42.0f, 0.999999f};
  return image;
}

void expect_bit_equal(const std::vector<float>& actual, const std::vector<float>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (size_t i = 0; i < actual.size(); ++i)
    EXPECT_EQ(std::bit_cast<uint32_t>(actual[i]), std::bit_cast<uint32_t>(expected[i]))
        << "value " << i << ": " << actual[i] << " != " << expected[i];
}

class ImageFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pem-image-io-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_ok(const std::string& name, const Image& image, const EncodeOptions& options) {
    const fs::path path = dir_ / name;
    const pem::Status written = pem::write_image(path, image, options);
    EXPECT_TRUE(written.ok()) << written.error().message;
    return path;
  }

  fs::path write_bytes(const std::string& name, const std::vector<uint8_t>& bytes) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
  }

  fs::path dir_;
};

// The integer codes a PNG holds, read with OpenImageIO directly (not premultiplied).
template <class T>
std::vector<T> png_codes(const fs::path& path, OIIO::TypeDesc type) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<T> codes(size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_EQ(spec.format, type);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, type, codes.data()));
  return codes;
}

// Values chosen around the rounding and clamping edges, in a 4 x 2 RGB image.
Image display_values() {
  Image image = Image::make(4, 2, 3);
  image.pixels = {0.0f, 1.0f, 0.5f,  0.25f, 1.5f, -0.1f,  std::numeric_limits<float>::quiet_NaN(), 0.998f, 0.002f,
                  1.0f / 255.0f, 0.5f / 255.0f, 0.49f / 255.0f,
                  std::numeric_limits<float>::infinity(), 0.75f, 0.1f,  0.6f, 0.7f, 0.8f,
                  0.9f, 0.05f, 0.3333f,  0.0001f, 0.9999f, 0.5f};
  return image;
}

TEST_F(ImageFiles, ExrFloatRoundTripIsBitExactThroughAFile) {
  const Image image = awkward_floats();
  const fs::path path = write_ok("float.exr", image, {});
  auto back = pem::read_image(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->width, 4u);
  EXPECT_EQ(back->height, 2u);
  EXPECT_EQ(back->channels, 3u);
  expect_bit_equal(back->pixels, image.pixels);
}

TEST(ImageMemory, ExrFloatRoundTripIsBitExactInMemory) {
  const Image image = awkward_floats();
  auto bytes = pem::encode_image(image, {});
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  auto back = pem::read_probe_memory(*bytes, "exr");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_bit_equal(back->image.pixels, image.pixels);
}

TEST_F(ImageFiles, ExrInMemoryMatchesTheFileByteForByteApartFromTheDate) {
  // OpenImageIO stamps capDate into every EXR header, so compare the pixels instead.
  const Image image = awkward_floats();
  auto bytes = pem::encode_image(image, {});
  ASSERT_TRUE(bytes.ok());
  auto from_file = pem::read_image(write_ok("f.exr", image, {}));
  auto from_memory = pem::read_image(write_bytes("m.exr", *bytes));
  ASSERT_TRUE(from_file.ok() && from_memory.ok());
  expect_bit_equal(from_memory->pixels, from_file->pixels);
}

TEST_F(ImageFiles, ExrHalfRoundTripIsWithinHalfPrecision) {
  Image image = Image::make(5, 1, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = std::pow(1.7f, float(i) - 5.0f) * (i % 3 ? 1.0f : -1.0f);
  const fs::path path = write_ok("half.exr", image, {ImageFormat::Exr, true, 8});
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
  auto back = pem::read_image(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    // Round to nearest with an 11-bit significand: relative error at most 2^-11.
    EXPECT_NEAR(back->pixels[i], image.pixels[i], std::abs(image.pixels[i]) * std::ldexp(1.0f, -11)) << i;
  }
}

TEST_F(ImageFiles, ExrIsZipCompressedWithRgbaChannelNames) {
  const fs::path path = write_ok("rgba.exr", Image::make(2, 2, 4, 0.5f), {});
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
  EXPECT_EQ(spec.channelnames, (std::vector<std::string>{"R", "G", "B", "A"}));
}

TEST_F(ImageFiles, ReadImageKeepsTheChannelCount) {
  auto back = pem::read_image(write_ok("rgba.exr", Image::make(3, 1, 4, 0.25f), {}));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->channels, 4u);
  EXPECT_EQ(back->pixels, std::vector<float>(12, 0.25f));
}

TEST_F(ImageFiles, Png8BitHoldsRoundedClampedCodes) {
  const fs::path path = write_ok("8.png", display_values(), {ImageFormat::Png, false, 8});
  const auto codes = png_codes<uint8_t>(path, OIIO::TypeDesc::UINT8);
  // round(v * 255) of clamp(v, 0, 1); NaN -> 0, +Inf -> 255.
  const std::vector<uint8_t> expected = {0, 255, 128, 64, 255, 0, 0, 254, 1, 1, 1, 0,
                                         255, 191, 26, 153, 178, 204, 229, 13, 85, 0, 255, 128};
  EXPECT_EQ(codes, expected);
}

TEST_F(ImageFiles, Png16BitHoldsRoundedClampedCodes) {
  const fs::path path = write_ok("16.png", display_values(), {ImageFormat::Png, false, 16});
  const auto codes = png_codes<uint16_t>(path, OIIO::TypeDesc::UINT16);
  std::vector<uint16_t> expected;
  for (float v : display_values().pixels) {
    const double clamped = v > 0.0f ? std::min(double(v), 1.0) : 0.0;
    expected.push_back(uint16_t(std::floor(clamped * 65535.0 + 0.5)));
  }
  EXPECT_EQ(codes, expected);
  EXPECT_EQ(codes[2], 32768);  // 0.5 * 65535 = 32767.5 rounds up
  EXPECT_EQ(codes[3], 16384);  // 0.25 * 65535 = 16383.75
}

TEST_F(ImageFiles, PngAlphaIsWrittenWithoutUnpremultiplying) {
  Image image = Image::make(1, 1, 4);
  image.pixels = {0.8f, 0.4f, 0.2f, 0.5f};
  const auto codes =
      png_codes<uint8_t>(write_ok("rgba.png", image, {ImageFormat::Png, false, 8}), OIIO::TypeDesc::UINT8);
  EXPECT_EQ(codes, (std::vector<uint8_t>{204, 102, 51, 128}));
}

TEST_F(ImageFiles, ReadImageGivesPngValuesAsStoredWithAlpha) {
  Image image = Image::make(1, 1, 4);
  image.pixels = {0.8f, 0.4f, 0.2f, 0.5f};
  auto back = pem::read_image(write_ok("rgba.png", image, {ImageFormat::Png, false, 8}));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const float expected[] = {204 / 255.0f, 102 / 255.0f, 51 / 255.0f, 128 / 255.0f};
  ASSERT_EQ(back->pixels.size(), 4u);
  for (size_t c = 0; c < 4; ++c) EXPECT_NEAR(back->pixels[c], expected[c], 1e-7f) << c;
}

TEST_F(ImageFiles, PngInMemoryIsTheSameBytesAsTheFile) {
  const EncodeOptions png{ImageFormat::Png, false, 8};
  auto bytes = pem::encode_image(display_values(), png);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  std::ifstream file(write_ok("8.png", display_values(), png), std::ios::binary);
  const std::vector<uint8_t> on_disk{std::istreambuf_iterator<char>(file), {}};
  EXPECT_EQ(*bytes, on_disk);
}

TEST(ImageMemory, RefusesAPngBitDepthOtherThan8Or16) {
  auto bytes = pem::encode_image(Image::make(1, 1, 3), {ImageFormat::Png, false, 12});
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.error().code, ErrorCode::InvalidArgument);
}

TEST(ImageMemory, RefusesAnEmptyImage) {
  EXPECT_FALSE(pem::encode_image(Image{}, {}).ok());
  EXPECT_FALSE(pem::encode_image(Image::make(2, 2, 5), {}).ok());
}

TEST_F(ImageFiles, WriteIntoAMissingDirectoryIsAnIoErrorNamingThePath) {
  const fs::path path = dir_ / "no" / "such" / "dir" / "out.png";
  const pem::Status written = pem::write_image(path, Image::make(1, 1, 3), {ImageFormat::Png, false, 8});
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.error().code, ErrorCode::Io);
  EXPECT_NE(written.error().message.find(path.string()), std::string::npos);
}

TEST_F(ImageFiles, MissingProbeIsNotFoundNamingThePath) {
  const fs::path path = dir_ / "absent.hdr";
  auto probe = pem::read_probe(path);
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, ErrorCode::NotFound);
  EXPECT_NE(probe.error().message.find(path.string()), std::string::npos);
}

TEST_F(ImageFiles, MissingImageIsNotFound) {
  auto image = pem::read_image(dir_ / "absent.exr");
  ASSERT_FALSE(image.ok());
  EXPECT_EQ(image.error().code, ErrorCode::NotFound);
}

TEST_F(ImageFiles, EmptyExrProbeIsAnError) {
  auto probe = pem::read_probe(write_bytes("empty.exr", {}));
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, ErrorCode::InvalidArgument);
}

TEST(ImageMemory, EveryTruncationOfAnExrIsAnError) {
  auto bytes = pem::encode_image(awkward_floats(), {});
  ASSERT_TRUE(bytes.ok());
  for (size_t size = 0; size < bytes->size(); size += 7) {
    auto probe = pem::read_probe_memory(std::span(bytes->data(), size), "exr");
    ASSERT_FALSE(probe.ok()) << "cut at " << size;
    EXPECT_FALSE(probe.error().message.empty());
  }
}

// Found by fuzz_probe: a few hundred bytes declaring a 1.7 GB attribute cost the decoder
// seconds and gigabytes before it failed.
TEST(ImageMemory, AnExrAttributeDeclaringMoreBytesThanTheFileHoldsIsRefusedNamingIt) {
  auto bytes = pem::encode_image(awkward_floats(), {});
  ASSERT_TRUE(bytes.ok());
  std::vector<uint8_t> file(bytes->begin(), bytes->begin() + 8);
  const char attribute[] = "cree\0string";  // name and type, each null-terminated
  file.insert(file.end(), attribute, attribute + sizeof(attribute));
  for (const int b : {0x00, 0x00, 0x58, 0x69}) file.push_back(uint8_t(b));  // 1767374848, little-endian
  file.insert(file.end(), bytes->begin() + 8, bytes->end());
  auto probe = pem::read_probe_memory(file, "exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("attribute 'cree' declares 1767374848 bytes"), std::string::npos)
      << probe.error().message;
}

TEST(ImageMemory, CorruptExrPixelDataIsAnErrorWithTheDecodersMessage) {
  Image image = Image::make(64, 32, 3);
  for (size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = float(i % 97) * 0.37f;
  auto bytes = pem::encode_image(image, {});
  ASSERT_TRUE(bytes.ok());
  for (size_t i = bytes->size() / 2; i < bytes->size(); ++i) (*bytes)[i] = uint8_t(i * 31);
  auto probe = pem::read_probe_memory(*bytes, "exr");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(probe.error().message.find("OpenEXR"), std::string::npos) << probe.error().message;
}

TEST_F(ImageFiles, GreyExrProbeIsExpandedToRgbWithANote) {
  Image grey = Image::make(4, 2, 1);
  for (size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = float(i) + 0.5f;
  auto probe = pem::read_probe(write_ok("grey.exr", grey, {}));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->info.file_channels, 1u);
  ASSERT_EQ(probe->image.channels, 3u);
  for (uint32_t i = 0; i < 8; ++i) EXPECT_EQ(probe->image.rgb(i % 4, i / 4), glm::vec3(float(i) + 0.5f));
  ASSERT_EQ(probe->info.notes.size(), 1u);
  EXPECT_NE(probe->info.notes[0].find("grey"), std::string::npos);
}

TEST_F(ImageFiles, RgbaExrProbeDropsAlphaWithANote) {
  Image rgba = Image::make(2, 1, 4);
  rgba.pixels = {1, 2, 3, 0.5f, 4, 5, 6, 0.25f};
  auto probe = pem::read_probe(write_ok("rgba.exr", rgba, {}));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->info.file_channels, 4u);
  EXPECT_EQ(probe->image.pixels, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  ASSERT_EQ(probe->info.notes.size(), 1u);
  EXPECT_NE(probe->info.notes[0].find("A"), std::string::npos);
}

TEST(ImageMemory, ProbeWithANanTexelIsReadAsStoredAndNoted) {
  Image image = Image::make(4, 2, 3, 1.0f);
  image.at(2, 1)[1] = std::numeric_limits<float>::quiet_NaN();
  auto probe = pem::read_probe_memory(*pem::encode_image(image, {}), "exr");
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_TRUE(std::isnan(probe->image.at(2, 1)[1]));
  EXPECT_DOUBLE_EQ(probe->info.peak_luminance, 1.0);
  ASSERT_FALSE(probe->info.notes.empty());
  EXPECT_NE(probe->info.notes.back().find("x=2, y=1"), std::string::npos) << probe->info.notes.back();
}

TEST(ImageMemory, ProbeStatisticsAreRec709PeakAndSolidAngleWeightedMean) {
  // 8 x 4: row j holds (j + 1, 0, 0), so Y = 0.2126 (j + 1); rows weigh by sin(theta_j).
  Image image = Image::make(8, 4, 3);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 8; ++x) image.at(x, y)[0] = float(y + 1);
  auto probe = pem::read_probe_memory(*pem::encode_image(image, {}), "x.EXR");
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  double weighted = 0, total = 0;
  for (uint32_t y = 0; y < 4; ++y) {
    const double w = std::sin(std::numbers::pi * (y + 0.5) / 4);
    weighted += w * 0.2126 * (y + 1);
    total += w;
  }
  EXPECT_DOUBLE_EQ(probe->info.peak_luminance, 0.2126 * 4);
  EXPECT_NEAR(probe->info.mean_luminance, weighted / total, 1e-12);
  EXPECT_EQ(probe->info.width, 8u);
  EXPECT_EQ(probe->info.height, 4u);
}

TEST(ImageMemory, ProbeInAnUnknownFormatIsUnsupported) {
  auto png = pem::encode_image(Image::make(2, 1, 3), {ImageFormat::Png, false, 8});
  ASSERT_TRUE(png.ok());
  auto probe = pem::read_probe_memory(*png, "png");
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, ErrorCode::Unsupported);
}

}  // namespace
