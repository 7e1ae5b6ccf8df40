// Radiance .hdr files built byte by byte: header variants, flat and RLE scanlines,
// orientations, and malformed data (which must give an error, never a bad read).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "image/image_io.hpp"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<uint8_t>;

const std::string kStandardHeader = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n";

// Six RGBE texels, 3 x 2, covering e = 0, denormal floats, the largest value and plain ones.
const Bytes kFlatPixels = {128, 64, 1, 129,  9, 9, 9, 0,        255, 255, 255, 255,
                           1, 2, 3, 1,       200, 100, 50, 140, 7, 0, 255, 136};

// m * 2^(e - 136), written out per texel of kFlatPixels.
const std::vector<float> kFlatValues = {1.0f, 0.5f, 0.0078125f,
                                        0.0f, 0.0f, 0.0f,
                                        std::ldexp(255.0f, 119), std::ldexp(255.0f, 119), std::ldexp(255.0f, 119),
                                        std::ldexp(1.0f, -135), std::ldexp(2.0f, -135), std::ldexp(3.0f, -135),
                                        3200.0f, 1600.0f, 800.0f,
                                        7.0f, 0.0f, 255.0f};

Bytes file_of(const std::string& header, const Bytes& pixels) {
  Bytes bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), pixels.begin(), pixels.end());
  return bytes;
}

class RadianceFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pem-radiance-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  pem::Expected<pem::DecodedProbe> read(const Bytes& bytes, const std::string& name = "probe.hdr") {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return pem::read_probe(path);
  }

  // Reads a 3 x 2 file holding kFlatPixels and checks every decoded value exactly.
  pem::DecodedProbe expect_flat_values(const std::string& header) {
    auto probe = read(file_of(header + "-Y 2 +X 3\n", kFlatPixels));
    EXPECT_TRUE(probe.ok()) << probe.error().message;
    if (!probe.ok()) return {};
    EXPECT_EQ(probe->image.width, 3u);
    EXPECT_EQ(probe->image.height, 2u);
    EXPECT_EQ(probe->image.pixels, kFlatValues);
    return std::move(probe).value();
  }

  fs::path dir_;
};

bool has_note_containing(const pem::DecodedProbe& probe, const std::string& text) {
  for (const auto& note : probe.info.notes)
    if (note.find(text) != std::string::npos) return true;
  return false;
}

TEST_F(RadianceFile, DecodesMantissaTimesTwoToTheExponentMinus136) {
  const auto probe = expect_flat_values(kStandardHeader);
  EXPECT_EQ(probe.info.file_channels, 3u);
  EXPECT_TRUE(probe.info.notes.empty());
}

TEST_F(RadianceFile, ReadsARepeatedMagicLine) { expect_flat_values("#?RADIANCE\n" + kStandardHeader); }

TEST_F(RadianceFile, ReadsAFileWhoseOnlyHeaderLineIsFormat) { expect_flat_values("FORMAT=32-bit_rle_rgbe\n\n"); }

TEST_F(RadianceFile, ReadsTheRgbeMagic) { expect_flat_values("#?RGBE\nFORMAT=32-bit_rle_rgbe\n\n"); }

TEST_F(RadianceFile, ReadsCommentsAndOtherHeaderLines) {
  expect_flat_values("#?RADIANCE\n# made by hand\nSOFTWARE=test\nFORMAT=32-bit_rle_rgbe\nPIXASPECT=1\n\n");
}

TEST_F(RadianceFile, RecordsAPaddedExposureWithoutApplyingIt) {
  const auto probe = expect_flat_values("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=  1.5  \n\n");
  EXPECT_TRUE(has_note_containing(probe, "EXPOSURE=1.5"));
}

TEST_F(RadianceFile, RecordsExposureZeroWithoutApplyingIt) {
  const auto probe = expect_flat_values("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=0\n\n");
  EXPECT_TRUE(has_note_containing(probe, "EXPOSURE=0"));
}

TEST_F(RadianceFile, SaysNothingAboutExposureOne) {
  const auto probe = expect_flat_values("#?RADIANCE\nEXPOSURE=1\nFORMAT=32-bit_rle_rgbe\n\n");
  EXPECT_TRUE(probe.info.notes.empty());
}

TEST_F(RadianceFile, NotesAnExposureLineItCannotParse) {
  const auto probe = expect_flat_values("#?RADIANCE\nEXPOSURE=bright\nFORMAT=32-bit_rle_rgbe\n\n");
  EXPECT_TRUE(has_note_containing(probe, "EXPOSURE=bright"));
}

// Width 10, height 2: each component of each scanline is a run of 4 then 6 literals.
struct RleCase {
  Bytes flat, rle;
  std::vector<float> values;
};

RleCase make_rle_case() {
  RleCase out;
  constexpr uint32_t w = 10;
  uint8_t component[2][4][w];
  for (uint32_t s = 0; s < 2; ++s)
    for (uint32_t c = 0; c < 4; ++c)
      for (uint32_t x = 0; x < w; ++x)
        component[s][c][x] = c == 3 ? uint8_t(130 + s + (x >= 4 ? x - 4 : 0))
                                    : uint8_t(x < 4 ? 17 * (c + 1) + s : 40 * c + 3 * x + s);
  for (uint32_t s = 0; s < 2; ++s) {
    out.rle.insert(out.rle.end(), {2, 2, 0, uint8_t(w)});
    for (uint32_t c = 0; c < 4; ++c) {
      out.rle.insert(out.rle.end(), {128 + 4, component[s][c][0], 6});
      out.rle.insert(out.rle.end(), component[s][c] + 4, component[s][c] + w);
    }
    for (uint32_t x = 0; x < w; ++x) {
      for (uint32_t c = 0; c < 4; ++c) out.flat.push_back(component[s][c][x]);
      for (uint32_t c = 0; c < 3; ++c)
        out.values.push_back(std::ldexp(float(component[s][c][x]), int(component[s][3][x]) - 136));
    }
  }
  return out;
}

TEST_F(RadianceFile, DecodesRleScanlinesExactly) {
  const RleCase rle = make_rle_case();
  auto probe = read(file_of(kStandardHeader + "-Y 2 +X 10\n", rle.rle));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.pixels, rle.values);
}

TEST_F(RadianceFile, DecodesFlatScanlinesOfRleWidthExactly) {
  const RleCase rle = make_rle_case();
  auto probe = read(file_of(kStandardHeader + "-Y 2 +X 10\n", rle.flat));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.pixels, rle.values);
}

TEST_F(RadianceFile, TreatsNarrowScanlinesAsFlatEvenWhenTheyLookLikeRle) {
  // Below width 8 the bytes 2, 2, 0, 3 are a texel, not an RLE marker.
  auto probe = read(file_of(kStandardHeader + "-Y 1 +X 3\n", {2, 2, 0, 3, 1, 1, 1, 136, 4, 4, 4, 136}));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.pixels[0], std::ldexp(2.0f, 3 - 136));
  EXPECT_EQ(probe->image.pixels[2], 0.0f);
  EXPECT_EQ(probe->image.pixels[3], 1.0f);
}

TEST_F(RadianceFile, FlipsABottomUpFile) {
  auto probe = read(file_of(kStandardHeader + "+Y 2 +X 3\n", kFlatPixels));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  // The first scanline in the file is the bottom row.
  EXPECT_EQ(probe->image.rgb(0, 1), glm::vec3(1.0f, 0.5f, 0.0078125f));
  EXPECT_EQ(probe->image.rgb(0, 0), glm::vec3(std::ldexp(1.0f, -135), std::ldexp(2.0f, -135), std::ldexp(3.0f, -135)));
}

TEST_F(RadianceFile, MirrorsARightToLeftFile) {
  auto probe = read(file_of(kStandardHeader + "-Y 2 -X 3\n", kFlatPixels));
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.rgb(2, 0), glm::vec3(1.0f, 0.5f, 0.0078125f));
}

TEST_F(RadianceFile, RefusesAColumnMajorFileAsUnsupported) {
  auto probe = read(file_of(kStandardHeader + "+X 3 -Y 2\n", kFlatPixels));
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::Unsupported);
}

TEST_F(RadianceFile, RefusesXyzePixelsAsUnsupported) {
  auto probe = read(file_of("#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 2 +X 3\n", kFlatPixels));
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::Unsupported);
}

TEST_F(RadianceFile, RefusesAHeaderWithNeitherMagicNorFormat) {
  auto probe = read(file_of("SOFTWARE=x\n\n-Y 2 +X 3\n", kFlatPixels));
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
}

TEST_F(RadianceFile, RefusesAMalformedResolutionLine) {
  for (const char* line : {"-Y 2 +X\n", "-Y 0 +X 3\n", "-Y -2 +X 3\n", "-Y 2 +X 3 junk\n", "Y 2 X 3\n"}) {
    auto probe = read(file_of(kStandardHeader + line, kFlatPixels));
    ASSERT_FALSE(probe.ok()) << line;
    EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument) << line;
  }
}

TEST_F(RadianceFile, RefusesAHugeSizeBeforeAllocating) {
  auto huge = read(file_of(kStandardHeader + "-Y 100000 +X 100000\n", kFlatPixels));
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().code, pem::ErrorCode::LimitExceeded);
  // Within the limit, but the data cannot hold it: an error without a 1.5 GiB image.
  auto big = read(file_of(kStandardHeader + "-Y 8192 +X 16384\n", kFlatPixels));
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().code, pem::ErrorCode::InvalidArgument);
}

TEST_F(RadianceFile, GivesAnErrorForEveryTruncationOfRleData) {
  const std::string header = kStandardHeader + "-Y 2 +X 10\n";
  const Bytes full = file_of(header, make_rle_case().rle);
  for (size_t size = 0; size < full.size(); ++size) {
    auto probe = read(Bytes(full.begin(), full.begin() + std::ptrdiff_t(size)));
    ASSERT_FALSE(probe.ok()) << "cut at " << size;
    EXPECT_NE(probe.error().message.find("probe.hdr"), std::string::npos);
  }
}

TEST_F(RadianceFile, GivesAnErrorForATruncatedFlatFile) {
  auto probe = read(file_of(kStandardHeader + "-Y 2 +X 3\n", Bytes(kFlatPixels.begin(), kFlatPixels.end() - 1)));
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
}

TEST_F(RadianceFile, GivesAnErrorForARunPastTheScanlineEnd) {
  Bytes rle = make_rle_case().rle;
  rle[4] = 128 + 11;  // a run of 11 in a scanline of 10
  auto probe = read(file_of(kStandardHeader + "-Y 2 +X 10\n", rle));
  ASSERT_FALSE(probe.ok());
  EXPECT_NE(probe.error().message.find("run length"), std::string::npos);
}

TEST_F(RadianceFile, GivesAnErrorForAZeroLengthRun) {
  Bytes rle = make_rle_case().rle;
  rle[4] = 128;
  EXPECT_FALSE(read(file_of(kStandardHeader + "-Y 2 +X 10\n", rle)).ok());
}

TEST_F(RadianceFile, GivesAnErrorForAnRleWidthMismatch) {
  Bytes rle = make_rle_case().rle;
  rle[3] = 9;
  EXPECT_FALSE(read(file_of(kStandardHeader + "-Y 2 +X 10\n", rle)).ok());
}

TEST_F(RadianceFile, GivesAnErrorForAnEmptyFile) {
  auto probe = read({});
  ASSERT_FALSE(probe.ok());
  EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument);
}

TEST_F(RadianceFile, AnswersRandomPixelDataWithAWholeImageOrAnInvalidArgument) {
  // Whatever follows the header, the reader answers with the image the header promises
  // (every value finite) or an error saying the data is bad: never a partial read.
  std::mt19937 random(7);
  int images = 0, errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes pixels = {2, 2, 0, 9};
    pixels.resize(random() % 160);
    for (size_t i = trial % 2 ? 4 : 0; i < pixels.size(); ++i) pixels[i] = uint8_t(random());
    const Bytes bytes = file_of(kStandardHeader + "-Y 2 +X 9\n", pixels);
    const auto probe = pem::read_probe_memory(bytes, "hdr");
    if (probe.ok()) {
      ++images;
      EXPECT_EQ(probe->image.width, 9u);
      EXPECT_EQ(probe->image.height, 2u);
      ASSERT_EQ(probe->image.pixels.size(), 9u * 2u * 3u);
      for (float v : probe->image.pixels) EXPECT_TRUE(std::isfinite(v));
    } else {
      ++errors;
      EXPECT_EQ(probe.error().code, pem::ErrorCode::InvalidArgument) << probe.error().message;
      EXPECT_FALSE(probe.error().message.empty());
    }
  }
  EXPECT_GT(images, 0);
  EXPECT_GT(errors, 0);
}

TEST(RadianceMemory, ReadsAFormatOnlyFileByItsHint) {
  const auto probe = pem::read_probe_memory(file_of("FORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n", kFlatPixels), "HDR");
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.pixels, kFlatValues);
}

TEST(RadianceMemory, ReadsAMagicFileWithoutAHint) {
  const auto probe = pem::read_probe_memory(file_of(kStandardHeader + "-Y 2 +X 3\n", kFlatPixels), "");
  ASSERT_TRUE(probe.ok()) << probe.error().message;
  EXPECT_EQ(probe->image.pixels, kFlatValues);
}

}  // namespace
