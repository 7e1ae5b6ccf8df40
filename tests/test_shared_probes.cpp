// The probes in ../shared/assets/probes read with the size, peak Y and mean(sa) that
// ../shared/assets/README.md lists, and the .exr conversions hold the .hdr's values.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "image/image_io.hpp"
#include "shared_assets.hpp"

namespace {

namespace fs = std::filesystem;

struct ListedProbe {
  const char* file;
  uint32_t width, height;
  double peak, mean;  // README's "peak Y" and "mean(sa)", 4 significant digits
};

const ListedProbe kListed[] = {
    {"apartment.half-zip.exr", 1024, 512, 23.31, 0.7216},
    {"apartment.hdr", 1024, 512, 23.31, 0.7216},
    {"spiaggia_di_mondello_1k.float32-zip.exr", 1024, 512, 7.095e4, 0.841},
    {"spiaggia_di_mondello_1k.hdr", 1024, 512, 7.095e4, 0.841},
    {"studio.hdr", 1024, 512, 3352, 2.219},
    {"venice.hdr", 1024, 512, 7.112, 0.6459},
};

// Names the probe in gtest's messages instead of dumping its bytes.
void PrintTo(const ListedProbe& probe, std::ostream* os) { *os << probe.file; }

fs::path probe_path(const std::string& file) { return pem::testing::shared_dir() / "assets" / "probes" / file; }

pem::DecodedProbe read_ok(const std::string& file) {
  auto probe = pem::read_probe(probe_path(file));
  EXPECT_TRUE(probe.ok()) << probe.error().message;
  return probe.ok() ? std::move(probe).value() : pem::DecodedProbe{};
}

class SharedProbe : public ::testing::TestWithParam<ListedProbe> {};

TEST_P(SharedProbe, ReadsWithTheListedSizePeakAndMean) {
  PEM_REQUIRE_SHARED();
  const ListedProbe& listed = GetParam();
  const pem::DecodedProbe probe = read_ok(listed.file);
  EXPECT_EQ(probe.info.width, listed.width);
  EXPECT_EQ(probe.info.height, listed.height);
  EXPECT_EQ(probe.image.channels, 3u);
  EXPECT_EQ(probe.info.file_channels, 3u);
  EXPECT_NEAR(probe.info.peak_luminance, listed.peak, 1e-3 * listed.peak);
  EXPECT_NEAR(probe.info.mean_luminance, listed.mean, 1e-3 * listed.mean);
}

std::string test_name(const ::testing::TestParamInfo<ListedProbe>& info) {
  std::string name = info.param.file;
  std::replace_if(name.begin(), name.end(), [](unsigned char c) { return !std::isalnum(c); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Readme, SharedProbe, ::testing::ValuesIn(kListed), test_name);

TEST(SharedProbes, EveryProbeFileInTheFolderIsListed) {
  PEM_REQUIRE_SHARED();
  for (const auto& entry : fs::directory_iterator(probe_path(""))) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hdr" && ext != ".exr") continue;
    const std::string file = entry.path().filename().string();
    EXPECT_TRUE(
        std::any_of(std::begin(kListed), std::end(kListed), [&](const ListedProbe& p) { return file == p.file; }))
        << file << " is not in the table of this test";
  }
}

TEST(SharedProbes, FloatExrConversionHoldsExactlyTheHdrValues) {
  PEM_REQUIRE_SHARED();
  const auto exr = read_ok("spiaggia_di_mondello_1k.float32-zip.exr");
  const auto hdr = read_ok("spiaggia_di_mondello_1k.hdr");
  EXPECT_EQ(exr.image.pixels, hdr.image.pixels);
}

TEST(SharedProbes, HalfExrConversionHoldsTheHdrValuesToHalfPrecision) {
  PEM_REQUIRE_SHARED();
  const auto exr = read_ok("apartment.half-zip.exr");
  const auto hdr = read_ok("apartment.hdr");
  ASSERT_EQ(exr.image.pixels.size(), hdr.image.pixels.size());
  size_t off = 0;
  for (size_t i = 0; i < hdr.image.pixels.size(); ++i) {
    // Half rounds to 2^-11 relative, or to 2^-25 absolute among its subnormals.
    const float h = hdr.image.pixels[i];
    if (std::abs(exr.image.pixels[i] - h) > std::abs(h) * std::ldexp(1.0f, -11) + std::ldexp(1.0f, -25)) ++off;
  }
  EXPECT_EQ(off, 0u);
}

TEST(SharedProbes, HdrDecodeAgreesWithOpenImageIOBitForBit) {
  PEM_REQUIRE_SHARED();
  for (const ListedProbe& listed : kListed) {
    const std::string file = listed.file;
    if (!file.ends_with(".hdr")) continue;
    const auto ours = read_ok(file);
    auto in = OIIO::ImageInput::open(probe_path(file).string());
    ASSERT_TRUE(in) << OIIO::geterror();
    std::vector<float> theirs(ours.image.pixels.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, theirs.data())) << in->geterror();
    EXPECT_TRUE(std::equal(theirs.begin(), theirs.end(), ours.image.pixels.begin(),
                           [](float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }))
        << file;
  }
}

}  // namespace
