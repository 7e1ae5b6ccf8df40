// Glossiness at and near its ends (spec/conventions.md: g in [0, 1], g = 1 the mirror
// exactly, no g may give NaN or Inf): the CPU stacks' lookups, the reference lobe integral,
// and a GPU render with the request's "glossiness".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "extreme_support.hpp"
#include "test_inputs.hpp"
#include "pem/pem_stack.hpp"
#include "probe/median_cut.hpp"

namespace {

using pem::testing::smooth_probe;
using pem::Direction;
using pem::Glossiness;
using pem::Image;
using pem::PemFilter;
using pem::PemSet;
using pem::TexelRect;
namespace ex = pem::testing::extremes;

// Increasing toward the mirror, both ends included.
constexpr double kGlossiness[] = {0.0, 1e-7, 1e-3, 0.5, 0.999, 1.0 - 1e-7, 1.0};
constexpr PemFilter kFilters[] = {PemFilter::Fast, PemFilter::Exact};

const char* name(PemFilter f) { return f == PemFilter::Fast ? "fast" : "exact"; }


// Random directions plus the awkward ones: both poles and both sides of the u seam (-X).
std::vector<Direction> directions(int random_count, uint32_t seed) {
  std::vector<Direction> dirs = {{0, 1, 0}, {0, -1, 0}, {-1, 0, 0}, {-1, 0, 1e-12}, {-1, 0, -1e-12}, {1, 0, 0}};
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  while (int(dirs.size()) < random_count + 6) {
    const Direction d{n(rng), n(rng), n(rng)};
    if (glm::length(d) > 1e-3) dirs.push_back(glm::normalize(d));
  }
  return dirs;
}

PemSet cpu_stacks(const Image& probe, uint32_t lights, PemFilter filter) {
  pem::PemBuildParams params;
  params.base_width = probe.width;
  params.filter = filter;
  auto set = pem::median_cut(probe, {lights, pem::SplitMethod::MedianEnergy});
  EXPECT_TRUE(set.ok());
  return pem::build_pem_set_cpu(probe, set->lights, params);
}

glm::dvec3 lookup_sum(const PemSet& set, const Direction& r, double g) {
  glm::dvec3 v(0.0);
  for (const auto& stack : set.stacks) v += pem::pem_lookup(stack, r, Glossiness{g});
  return v;
}

// Root mean square over directions and channels of a - b.
template <class A, class B>
double rms_difference(const std::vector<Direction>& dirs, A&& a, B&& b) {
  double sum = 0.0;
  for (const Direction& r : dirs) {
    const glm::dvec3 d = a(r) - b(r);
    sum += glm::dot(d, d);
  }
  return std::sqrt(sum / (3.0 * double(dirs.size())));
}

TEST(ExtremeGlossiness, EveryCpuStackLookupIsFiniteAndNonNegative) {
  const Image probe = smooth_probe(64);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = cpu_stacks(probe, 4, f);
    for (const Direction& r : directions(24, 1))
      for (double g : kGlossiness) {
        const glm::dvec3 v = lookup_sum(set, r, g);
        for (int c = 0; c < 3; ++c) {
          ASSERT_TRUE(std::isfinite(v[c])) << "g " << g << " r " << r.x << "," << r.y << "," << r.z;
          ASSERT_GE(v[c], 0.0) << "g " << g;
        }
      }
  }
}

// docs/pem.md: a constant probe's lookups are the constant within 2e-3 at radiance 2 (float;
// both filters keep constants by construction); the lobe integral is normalised by its own
// quadrature, so it keeps them to double precision.
TEST(ExtremeGlossiness, ConstantProbeGivesItsRadianceAtEveryGlossiness) {
  const float c = 3.0f;
  const Image probe = Image::make(64, 32, 3, c);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = cpu_stacks(probe, 4, f);
    for (const Direction& r : directions(16, 2))
      for (double g : kGlossiness) {
        const glm::dvec3 v = lookup_sum(set, r, g);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(v[k], c, 1e-3 * c) << "g " << g;
      }
  }
  for (const Direction& r : directions(16, 3))
    for (double g : kGlossiness) {
      const glm::dvec3 v = pem::exact_lobe_integral(probe, {0, 0, 64, 32}, r, Glossiness{g});
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(v[k], c, 1e-9 * c) << "g " << g;
    }
}

// The lobe is a normalised non-negative weight: no g can lift a value above the largest
// radiance of the texels it averages (nor below 0), however spiky the probe.
TEST(ExtremeGlossiness, LobeIntegralNeverExceedsTheLargestRadianceOfItsRegion) {
  std::mt19937 rng(4);
  std::lognormal_distribution<float> radiance(0.0f, 3.0f);
  Image probe = Image::make(64, 32, 3);
  for (float& v : probe.pixels) v = radiance(rng);
  for (const TexelRect& rect : {TexelRect{0, 0, 64, 32}, TexelRect{5, 3, 29, 17}}) {
    glm::dvec3 peak(0.0);
    for (uint32_t y = rect.y0; y < rect.y1; ++y)
      for (uint32_t x = rect.x0; x < rect.x1; ++x) peak = glm::max(peak, glm::dvec3(probe.rgb(x, y)));
    for (const Direction& r : directions(24, 5))
      for (double g : kGlossiness) {
        const glm::dvec3 v = pem::exact_lobe_integral(probe, rect, r, Glossiness{g});
        for (int k = 0; k < 3; ++k) {
          ASSERT_TRUE(std::isfinite(v[k])) << "g " << g;
          ASSERT_GE(v[k], 0.0) << "g " << g;
          ASSERT_LE(v[k], peak[k] * (1.0 + 1e-12)) << "g " << g << " rect x0 " << rect.x0;
        }
      }
  }
}

// Along g = 0, 1e-7, 1e-3, 0.5, 0.999, 1 - 1e-7, 1 the lobe narrows, so on a smooth probe
// the distance to the mirror lookup never grows; it ends at exactly 0.
TEST(ExtremeGlossiness, LobeIntegralApproachesTheMirrorMonotonicallyAsGlossinessTendsToOne) {
  const Image probe = smooth_probe(64);
  const TexelRect all{0, 0, 64, 32};
  const auto dirs = directions(24, 6);
  const auto mirror = [&](const Direction& r) { return pem::exact_lobe_integral(probe, all, r, Glossiness{1.0}); };
  double previous = std::numeric_limits<double>::infinity();
  for (double g : kGlossiness) {
    const double err = rms_difference(
        dirs, [&](const Direction& r) { return pem::exact_lobe_integral(probe, all, r, Glossiness{g}); }, mirror);
    std::printf("[ lobe integral ] g = %-10.8g RMS distance to the mirror %.3e\n", g, err);
    EXPECT_LE(err, previous * (1.0 + 1e-9)) << "g " << g;
    previous = err;
  }
  EXPECT_EQ(previous, 0.0);
}

TEST(ExtremeGlossiness, CpuStackLookupApproachesTheMirrorLookupMonotonicallyAsGlossinessTendsToOne) {
  const Image probe = smooth_probe(64);
  const auto dirs = directions(24, 7);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = cpu_stacks(probe, 4, f);
    const auto mirror = [&](const Direction& r) { return lookup_sum(set, r, 1.0); };
    double previous = std::numeric_limits<double>::infinity();
    for (double g : kGlossiness) {
      const double err = rms_difference(
          dirs, [&](const Direction& r) { return lookup_sum(set, r, g); }, mirror);
      std::printf("[ %s stacks ] g = %-10.8g RMS distance to the mirror lookup %.3e\n", name(f), g, err);
      EXPECT_LE(err, previous * (1.0 + 1e-9)) << "g " << g;
      previous = err;
    }
    EXPECT_EQ(previous, 0.0);
  }
}

// At a pole every azimuth names the same direction, so a lookup there has one value,
// whatever tiny (or signed-zero) x and z the direction carries: the ground plane's normal
// is exactly +Y. Sun-lit probes give the levels steep gradients across the polar rows. At
// g = 0 that value is the lobe integral's within the documented bound (docs/pem.md: 0.02 x
// the mean radiance).
TEST(ExtremeGlossiness, CpuStackLookupAtAPoleIsTheSameFromEveryAzimuth) {
  Image probe = ex::sun_probe(64, {0.4, 1.0, 0.2}, 500.0f, 0.2f);
  const Image south = ex::sun_probe(64, {-0.3, -1.0, 0.5}, 300.0f, 0.0f);
  for (size_t i = 0; i < probe.pixels.size(); ++i) probe.pixels[i] += south.pixels[i];
  const TexelRect all{0, 0, 64, 32};
  double mean = 0.0;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 64; ++x)
      mean +=
          pem::luminance(glm::dvec3(probe.rgb(x, y))) * pem::texel_solid_angle(y, 64, 32) / (4.0 * std::numbers::pi);
  for (PemFilter f : kFilters) {
    SCOPED_TRACE(name(f));
    const PemSet set = cpu_stacks(probe, 4, f);
    for (double pole : {1.0, -1.0}) {
      for (double g : kGlossiness) {
        const double e = 1e-9;
        const Direction around[] = {{0.0, pole, 0.0}, {-0.0, pole, -0.0}, {e, pole, 0.0}, {-e, pole, 0.0},
                                    {0.0, pole, e},   {0.0, pole, -e},    {-e, pole, -e}, {e, pole, -e}};
        const glm::dvec3 at_pole = lookup_sum(set, around[0], g);
        for (const Direction& r : around) {
          const glm::dvec3 v = lookup_sum(set, glm::normalize(r), g);
          for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(v[k], at_pole[k], 1e-6 * mean)
                << "pole " << pole << " g " << g << " from (" << r.x << ", " << r.z << ")";
        }
      }
      const Direction r{0.0, pole, 0.0};
      const double lookup = pem::luminance(lookup_sum(set, r, 0.0));
      const double exact = pem::luminance(pem::exact_lobe_integral(probe, all, r, Glossiness{0.0}));
      std::printf("[ %s ] pole %+.0f, g = 0: lookup %.5f, lobe integral %.5f, mean radiance %.5f\n", name(f), pole,
                  lookup, exact, mean);
      EXPECT_NEAR(lookup, exact, 0.02 * mean) << "pole " << pole;
    }
  }
}

// ---- GPU renders with the request's glossiness ---------------------------------------------

class ExtremeGlossinessGpu : public ex::ExtremeGpuTest {};

// A white plane seen from straight above: every pixel is the plane, r' within 10 deg of +Y.
pem::api::RenderRequest plane_request(const std::string& scene, const std::string& probe, double g) {
  auto request = ex::small_request(scene, probe, ex::top_down(4.0));
  request.lights = 4;
  request.glossiness = g;
  return request;
}

// Never above c (the lobe is normalised), and below it by at most the documented lookup
// error against the lobe integral (docs/pem.md, fraction of the mean radiance): the plane
// itself shadows the regions below its horizon, and at the pole the 32 x 16 Lambert level
// still holds ~0.1 % of each of them (its first row is 5.6 deg from the zenith).
TEST_F(ExtremeGlossinessGpu, RenderOfAConstantProbeIsItsRadianceAtEveryGlossiness) {
  const float c = 0.5f;
  const std::string probe = ex::write_probe(dir() / "constant.exr", Image::make(64, 32, 3, c));
  const std::string scene = ex::write_gltf(dir() / "plane.gltf", {ex::ground(1.0f)});
  const double bounds[] = {0.02, 0.02, 0.02, 0.04, 0.04, 1e-3, 1e-6};  // per kGlossiness
  for (size_t i = 0; i < std::size(kGlossiness); ++i) {
    const double g = kGlossiness[i];
    SCOPED_TRACE(g);
    const auto result = pem::api::render(gpu(), plane_request(scene, probe, g));
    PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
    ASSERT_EQ(ex::covered_pixels(result->frame), 32u * 32u);
    double lo = 1e30, hi = -1e30;
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x)
        for (int k = 0; k < 3; ++k) {
          lo = std::min(lo, double(result->frame.at(x, y)[k]));
          hi = std::max(hi, double(result->frame.at(x, y)[k]));
        }
    std::printf("[ constant probe %.1f ] g = %-10.8g frame in [%.6f, %.6f]\n", c, g, lo, hi);
    EXPECT_LE(hi, c * (1.0 + 1e-5));
    EXPECT_GE(lo, c * (1.0 - bounds[i]));
  }
}

// The same plane under a smooth probe: the frame moves toward the mirror frame (g = 1)
// without ever moving away along the sequence.
TEST_F(ExtremeGlossinessGpu, RenderApproachesTheMirrorFrameMonotonicallyAsGlossinessTendsToOne) {
  const std::string probe = ex::write_probe(dir() / "smooth.exr", smooth_probe(64));
  const std::string scene = ex::write_gltf(dir() / "plane.gltf", {ex::ground(1.0f)});
  std::vector<Image> frames;
  for (double g : kGlossiness) {
    const auto result = pem::api::render(gpu(), plane_request(scene, probe, g));
    PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
    frames.push_back(result->frame);
  }
  const Image& mirror = frames.back();
  double mirror_rms = 0.0;
  for (float v : mirror.pixels) mirror_rms += double(v) * v;
  mirror_rms = std::sqrt(mirror_rms / double(mirror.pixels.size()));
  double previous = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < frames.size(); ++i) {
    double sum = 0.0;
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x)
        for (int k = 0; k < 3; ++k) sum += std::pow(double(frames[i].at(x, y)[k]) - mirror.at(x, y)[k], 2);
    const double err = std::sqrt(sum / (32.0 * 32.0 * 3.0));
    std::printf("[ render ] g = %-10.8g RMS distance to the mirror frame %.3e\n", kGlossiness[i], err);
    EXPECT_LE(err, previous * (1.0 + 1e-6) + 1e-7) << "g " << kGlossiness[i];
    if (kGlossiness[i] == 1.0 - 1e-7) {
      EXPECT_LT(err, 1e-3 * mirror_rms) << "g = 1 - 1e-7 is not yet the mirror";
    }
    previous = err;
  }
}

// A ground plane's normal is exactly +Y: the GPU must shade it with the one value the CPU
// lookup gives at the pole (pem_level_sample), not with a polar row read at whatever
// azimuth atan(0, 0) gives the shader.
TEST_F(ExtremeGlossinessGpu, GroundFacingTheZenithIsShadedAsTheCpuLookupAtThePole) {
  const Image probe = ex::sun_probe(64, {0.4, 1.0, 0.2}, 500.0f, 0.2f);
  const std::string file = ex::write_probe(dir() / "sun.exr", probe);
  const std::string scene = ex::write_gltf(dir() / "plane.gltf", {ex::ground(1.0f)});
  auto request = plane_request(scene, file, 0.0);
  request.lights = 1;
  const auto result = pem::api::render(gpu(), request);
  PEM_EXPECT_FINITE_FRAME(result, 32u, 32u);
  const PemSet set = cpu_stacks(probe, 1, PemFilter::Fast);
  const glm::dvec3 expected = lookup_sum(set, {0, 1, 0}, 0.0);
  const double exact = pem::exact_lobe_integral(probe, {0, 0, 64, 32}, {0, 1, 0}, Glossiness{0.0}).g;
  std::printf("[ zenith ] GPU %.5f, CPU lookup %.5f, lobe integral %.5f\n", result->frame.at(16, 16)[1], expected.g,
              exact);
  double worst = 0.0;
  for (uint32_t y = 0; y < 32; ++y)
    for (uint32_t x = 0; x < 32; ++x)
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(result->frame.at(x, y)[k] / expected[k] - 1.0));
  EXPECT_LE(worst, 1e-4) << "largest relative difference from the CPU lookup at the pole";
}

}  // namespace
