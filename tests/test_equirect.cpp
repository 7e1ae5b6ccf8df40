#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "probe/equirect.hpp"

namespace {

using pem::Degrees;
using pem::Direction;

TEST(Equirect, ImageCentreFacesPlusX) {
  const auto uv = pem::direction_to_uv({1, 0, 0});
  EXPECT_NEAR(uv.x, 0.5, 1e-12);
  EXPECT_NEAR(uv.y, 0.5, 1e-12);
}

TEST(Equirect, QuarterFacesMinusZAndThreeQuartersPlusZ) {
  EXPECT_NEAR(pem::direction_to_uv({0, 0, -1}).x, 0.25, 1e-12);
  EXPECT_NEAR(pem::direction_to_uv({0, 0, 1}).x, 0.75, 1e-12);
}

TEST(Equirect, TopRowIsPlusY) {
  EXPECT_NEAR(pem::direction_to_uv({0, 1, 0}).y, 0.0, 1e-12);
  EXPECT_NEAR(pem::direction_to_uv({0, -1, 0}).y, 1.0, 1e-12);
}

TEST(Equirect, InverseMappingRoundTrips) {
  for (double u = 0.01; u < 1.0; u += 0.07)
    for (double v = 0.02; v < 1.0; v += 0.09) {
      const auto uv = pem::direction_to_uv(pem::uv_to_direction({u, v}));
      EXPECT_NEAR(uv.x, u, 1e-12);
      EXPECT_NEAR(uv.y, v, 1e-12);
    }
}

TEST(Equirect, TexelSolidAnglesSumToFourPi) {
  const uint32_t w = 64, h = 32;
  double total = 0;
  for (uint32_t j = 0; j < h; ++j) total += w * pem::texel_solid_angle(j, w, h);
  // The midpoint rule on sin(theta) converges to 4pi as O(1/H^2).
  EXPECT_NEAR(total, 4 * std::numbers::pi, 4 * std::numbers::pi * 1e-3);
}

TEST(Equirect, RotationNinetyMovesPlusXContentTowardMinusZ) {
  // Looking toward -Z after a +90 degree turn sees what the unrotated probe had at +X.
  const Direction p = pem::world_to_probe({0, 0, -1}, Degrees{90});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.z, 0.0, 1e-12);
}

TEST(Equirect, BilinearWrapsInUAndClampsInV) {
  auto probe = pem::Image::make(4, 2, 3);
  probe.at(0, 0)[0] = 1.0f;  // left edge, top row
  probe.at(3, 0)[0] = 3.0f;  // right edge, top row
  // u = 0 lies halfway between the centres of texels 3 and 0.
  EXPECT_NEAR(pem::sample_bilinear(probe, {0.0, 0.0}).x, 2.0, 1e-12);
  // Above the first row's centre the value clamps to that row.
  EXPECT_NEAR(pem::sample_bilinear(probe, {0.125, 0.0}).x, 1.0, 1e-12);
}

}  // namespace
