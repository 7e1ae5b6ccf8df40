#include "flip.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec3.hpp>

#include "image_pair.hpp"

namespace pem::api {
namespace {

constexpr double kPi = std::numbers::pi;

// The paper's exponents and thresholds, as NVlabs/flip has them.
constexpr double kQc = 0.7;    // colour-difference exponent
constexpr double kPc = 0.4;    // the fraction of cmax below which errors are spread over [0, pt]
constexpr double kPt = 0.95;
constexpr double kQf = 0.5;    // feature-difference exponent
constexpr double kEdgeWidth = 0.082;  // degrees, peak to trough of the edge detector: 2 sigma

// Contrast sensitivity of each opponent channel as a sum of two Gaussians in the paper's
// form a sqrt(pi / b) exp(-pi^2 x^2 / b), x in degrees. The achromatic and red-green
// channels use one Gaussian (a2 = 0; their b2 = 1e-5 is the implementation's placeholder).
struct SumOfGaussians {
  double a1, b1, a2, b2;
};
constexpr std::array<SumOfGaussians, 3> kContrastSensitivity = {{
    {1.0, 0.0047, 0.0, 1e-5},     // achromatic
    {1.0, 0.0053, 0.0, 1e-5},     // red-green
    {34.1, 0.04, 13.5, 0.025},    // blue-yellow
}};

// sRGB primaries to CIE XYZ (D65), the exact rational matrix NVlabs/flip uses.
glm::dvec3 linear_rgb_to_xyz(glm::dvec3 c) {
  return {(10135552.0 * c.r + 8788810.0 * c.g + 4435075.0 * c.b) / 24577794.0,
          (2613072.0 * c.r + 8788810.0 * c.g + 887015.0 * c.b) / 12288897.0,
          (1425312.0 * c.r + 8788810.0 * c.g + 70074185.0 * c.b) / 73733382.0};
}

const glm::dmat3& xyz_to_linear_rgb() {
  static const glm::dmat3 inverse = glm::inverse(glm::dmat3(
      linear_rgb_to_xyz({1, 0, 0}), linear_rgb_to_xyz({0, 1, 0}), linear_rgb_to_xyz({0, 0, 1})));
  return inverse;
}

// The reference white is the matrix's own white, so RGB white has a = b = 0 exactly.
const glm::dvec3& white() {
  static const glm::dvec3 value = linear_rgb_to_xyz({1, 1, 1});
  return value;
}

// YCxCz, the opponent space FLIP filters in: CIELAB without its cube root, so it is linear
// in XYZ and can be filtered.
glm::dvec3 xyz_to_ycxcz(glm::dvec3 xyz) {
  const glm::dvec3 n = xyz / white();
  return {116.0 * n.y - 16.0, 500.0 * (n.x - n.y), 200.0 * (n.y - n.z)};
}

glm::dvec3 ycxcz_to_xyz(glm::dvec3 c) {
  const double y = (c.x + 16.0) / 116.0;
  return glm::dvec3(y + c.y / 500.0, y, y - c.z / 200.0) * white();
}

glm::dvec3 xyz_to_lab(glm::dvec3 xyz) {
  constexpr double delta = 6.0 / 29.0;
  const auto f = [](double t) {
    return t > delta * delta * delta ? std::cbrt(t) : t / (3.0 * delta * delta) + 4.0 / 29.0;
  };
  const glm::dvec3 n = xyz / white();
  const double fx = f(n.x), fy = f(n.y), fz = f(n.z);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

// The Hunt effect: chroma is perceived weaker at low luminance, so a* and b* scale with L*.
glm::dvec3 hunt_adjust(glm::dvec3 lab) { return {lab.x, 0.01 * lab.x * lab.y, 0.01 * lab.x * lab.z}; }

// HyAB (Abasi et al. 2020): city-block in lightness, Euclidean in chroma; better than
// Euclidean Lab for large differences.
double hyab(glm::dvec3 a, glm::dvec3 b) {
  const double da = a.y - b.y, db = a.z - b.z;
  return std::abs(a.x - b.x) + std::sqrt(da * da + db * db);
}

glm::dvec3 perceived_lab(glm::dvec3 linear_rgb) { return hunt_adjust(xyz_to_lab(linear_rgb_to_xyz(linear_rgb))); }

// The largest colour difference the remapping expects: green against blue, the farthest
// pair of the RGB cube in Hunt-adjusted Lab, raised to qc.
double cmax() {
  static const double value = std::pow(hyab(perceived_lab({0, 1, 0}), perceived_lab({0, 0, 1})), kQc);
  return value;
}

// Spreads the compressed colour difference over [0, 1]: [0, pc cmax) onto [0, pt), the
// rest onto [pt, 1], so ordinary errors use most of the range.
double remap_colour_difference(double d) {
  const double pccmax = kPc * cmax();
  return d < pccmax ? d * (kPt / pccmax) : kPt + (d - pccmax) / (cmax() - pccmax) * (1.0 - kPt);
}

// One channel of an image, row 0 at the top.
struct Plane {
  size_t width = 0, height = 0;
  std::vector<double> v;
};

Plane make_plane(size_t width, size_t height) { return {width, height, std::vector<double>(width * height)}; }

enum class Axis { X, Y };

// One 1D pass, replicating edge pixels as NVlabs/flip does. A zero-sum kernel (the
// derivatives) is applied to differences from the centre pixel: mathematically the same,
// but a flat neighbourhood then gives exactly 0 however the normalised weights round,
// which keeps the feature term of flat regions at 0 (qf = 0.5 would magnify 1e-17 to 1e-9).
// Both directions walk memory in rows, so the inner loops are contiguous.
Plane convolve(const Plane& in, const std::vector<double>& kernel, Axis axis, bool zero_sum) {
  Plane out = make_plane(in.width, in.height);
  const auto r = std::ptrdiff_t(kernel.size() / 2);
  const size_t w = in.width;
  if (axis == Axis::X) {
    std::vector<double> padded(w + 2 * size_t(r));
    for (size_t y = 0; y < in.height; ++y) {
      const double* row = in.v.data() + y * w;
      for (size_t i = 0; i < padded.size(); ++i)
        padded[i] = row[size_t(std::clamp(std::ptrdiff_t(i) - r, std::ptrdiff_t(0), std::ptrdiff_t(w) - 1))];
      for (size_t x = 0; x < w; ++x) {
        const double centre = zero_sum ? row[x] : 0.0;
        double sum = 0;
        for (size_t k = 0; k < kernel.size(); ++k) sum += kernel[k] * (padded[x + k] - centre);
        out.v[y * w + x] = sum;
      }
    }
    return out;
  }
  const auto last = std::ptrdiff_t(in.height) - 1;
  for (size_t y = 0; y < in.height; ++y) {
    double* dst = out.v.data() + y * w;
    const double* centre = in.v.data() + y * w;
    for (std::ptrdiff_t i = -r; i <= r; ++i) {
      const double* src = in.v.data() + size_t(std::clamp(std::ptrdiff_t(y) + i, std::ptrdiff_t(0), last)) * w;
      const double weight = kernel[size_t(i + r)];
      if (zero_sum)
        for (size_t x = 0; x < w; ++x) dst[x] += weight * (src[x] - centre[x]);
      else
        for (size_t x = 0; x < w; ++x) dst[x] += weight * src[x];
    }
  }
  return out;
}

Plane separable(const Plane& in, const std::vector<double>& along_x, const std::vector<double>& along_y,
                bool x_zero_sum, bool y_zero_sum) {
  return convolve(convolve(in, along_x, Axis::X, x_zero_sum), along_y, Axis::Y, y_zero_sum);
}

// What the observer sees of one image: Hunt-adjusted Lab after contrast-sensitivity
// filtering, and the edge and point strengths of its lightness.
struct Perceived {
  std::vector<glm::dvec3> lab;
  std::vector<double> edges, points;
};

Perceived perceive(const Image& display, const FlipSpatialFilters& spatial, const FlipFeatureFilters& features) {
  const size_t w = display.width, h = display.height, n = w * h;
  std::array<Plane, 3> opponent = {make_plane(w, h), make_plane(w, h), make_plane(w, h)};
  for (size_t i = 0; i < n; ++i) {
    const float* px = display.pixels.data() + i * display.channels;
    glm::dvec3 rgb;
    // Display values outside [0, 1] (or NaN) cannot be shown: clamp them as a display would.
    for (int c = 0; c < 3; ++c) rgb[c] = srgb_decode(px[c] > 0.0f ? std::min(px[c], 1.0f) : 0.0f);
    const glm::dvec3 ycxcz = xyz_to_ycxcz(linear_rgb_to_xyz(rgb));
    for (int c = 0; c < 3; ++c) opponent[size_t(c)].v[i] = ycxcz[c];
  }

  std::array<Plane, 3> filtered = {make_plane(w, h), make_plane(w, h), make_plane(w, h)};
  for (size_t c = 0; c < 3; ++c)
    for (const auto& term : spatial.channels[c].terms) {
      const Plane part = separable(opponent[c], term, term, false, false);
      for (size_t i = 0; i < n; ++i) filtered[c].v[i] += part.v[i];
    }

  Perceived out;
  out.lab.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 ycxcz(filtered[0].v[i], filtered[1].v[i], filtered[2].v[i]);
    // Filtering can leave the RGB cube; the paper clamps to it before Lab.
    const glm::dvec3 rgb = glm::clamp(xyz_to_linear_rgb() * ycxcz_to_xyz(ycxcz), 0.0, 1.0);
    out.lab[i] = perceived_lab(rgb);
  }

  // Features on lightness normalised to [0, 1]: (Y + 16) / 116 undoes YCxCz's scaling.
  Plane lightness = make_plane(w, h);
  for (size_t i = 0; i < n; ++i) lightness.v[i] = (opponent[0].v[i] + 16.0) / 116.0;
  const Plane blurred_x = convolve(lightness, features.gaussian, Axis::X, false);
  const Plane dx = separable(lightness, features.edge, features.gaussian, true, false);
  const Plane ddx = separable(lightness, features.point, features.gaussian, true, false);
  const Plane dy = convolve(blurred_x, features.edge, Axis::Y, true);
  const Plane ddy = convolve(blurred_x, features.point, Axis::Y, true);
  out.edges.resize(n);
  out.points.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.edges[i] = std::sqrt(dx.v[i] * dx.v[i] + dy.v[i] * dy.v[i]);
    out.points[i] = std::sqrt(ddx.v[i] * ddx.v[i] + ddy.v[i] * ddy.v[i]);
  }
  return out;
}

}  // namespace

FlipSpatialFilters flip_spatial_filters(double ppd) {
  FlipSpatialFilters f;
  // Three standard deviations of the widest Gaussian (b = 0.04: sigma = sqrt(b / 2) / pi degrees).
  double widest = 0;
  for (const auto& g : kContrastSensitivity) widest = std::max({widest, g.b1, g.b2});
  f.radius = int(std::ceil(3.0 * std::sqrt(widest / (2.0 * kPi * kPi)) * ppd));
  const size_t width = size_t(2 * f.radius + 1);
  for (size_t c = 0; c < 3; ++c) {
    const auto& g = kContrastSensitivity[c];
    // Each Gaussian a sqrt(pi/b) exp(-pi^2 r^2 / b) of the 2D kernel is the product of two
    // 1D factors sqrt(a sqrt(pi/b)) exp(-pi^2 x^2 / b): one separable term per Gaussian.
    double norm2 = 0;
    for (const auto& [a, b] : {std::pair{g.a1, g.b1}, std::pair{g.a2, g.b2}}) {
      if (a == 0.0) continue;
      std::vector<double> term(width);
      double sum = 0;
      for (size_t i = 0; i < width; ++i) {
        const double x = double(std::ptrdiff_t(i) - f.radius) / ppd;
        term[i] = std::sqrt(a * std::sqrt(kPi / b)) * std::exp(-kPi * kPi * x * x / b);
        sum += term[i];
      }
      norm2 += sum * sum;
      f.channels[c].terms.push_back(std::move(term));
    }
    // The 2D kernel sums to sum_k (sum of term k)^2: scale every term by its square root's inverse.
    const double scale = 1.0 / std::sqrt(norm2);
    for (auto& term : f.channels[c].terms)
      for (double& v : term) v *= scale;
  }
  return f;
}

FlipFeatureFilters flip_feature_filters(double ppd) {
  FlipFeatureFilters f;
  const double sigma = 0.5 * kEdgeWidth * ppd;
  f.radius = int(std::ceil(3.0 * sigma));
  const size_t width = size_t(2 * f.radius + 1);
  f.gaussian.resize(width);
  f.edge.resize(width);
  f.point.resize(width);
  for (size_t i = 0; i < width; ++i) {
    const double x = double(std::ptrdiff_t(i) - f.radius);
    f.gaussian[i] = std::exp(-x * x / (2.0 * sigma * sigma));
    f.edge[i] = -x * f.gaussian[i];                                      // first derivative
    f.point[i] = (x * x / (sigma * sigma) - 1.0) * f.gaussian[i];        // second derivative
  }
  // The Gaussian sums to 1; each derivative's lobes to +1 and -1, so a unit step or peak
  // gives a response of 1 whatever the width.
  const auto normalise_lobes = [](std::vector<double>& k) {
    double positive = 0, negative = 0;
    for (double v : k) (v > 0 ? positive : negative) += v;
    for (double& v : k) v /= v > 0 ? positive : -negative;
  };
  double sum = 0;
  for (double v : f.gaussian) sum += v;
  for (double& v : f.gaussian) v /= sum;
  normalise_lobes(f.edge);
  normalise_lobes(f.point);
  return f;
}

Expected<Image> ldr_flip(const Image& test, const Image& reference, double ppd) {
  PEM_CHECK(check_image_pair(test, reference));
  if (!(ppd >= kFlipMinPpd && ppd <= kFlipMaxPpd))
    return make_error(ErrorCode::InvalidArgument, "FLIP: pixels per degree must be between " +
                                                      std::to_string(int(kFlipMinPpd)) + " and " +
                                                      std::to_string(int(kFlipMaxPpd)));
  // Nothing to compare; the filters' edge replication needs at least one pixel per row.
  if (test.empty()) return Image::make(test.width, test.height, 1);
  const FlipSpatialFilters spatial = flip_spatial_filters(ppd);
  const FlipFeatureFilters features = flip_feature_filters(ppd);
  const Perceived t = perceive(test, spatial, features);
  const Perceived r = perceive(reference, spatial, features);
  Image out = Image::make(test.width, test.height, 1);
  for (size_t i = 0; i < out.pixels.size(); ++i) {
    const double colour = remap_colour_difference(std::pow(hyab(t.lab[i], r.lab[i]), kQc));
    // Normalised lobes bound each detector's response by 1 per axis, sqrt(2) in magnitude.
    const double feature = std::pow(
        std::max(std::abs(t.edges[i] - r.edges[i]), std::abs(t.points[i] - r.points[i])) / std::sqrt(2.0), kQf);
    // Feature differences raise the colour error toward 1 (an exponent below 1).
    out.pixels[i] = float(std::pow(colour, 1.0 - feature));
  }
  return out;
}

Expected<Image> flip_error_map(const Image& test, const Image& reference, const FlipOptions& options) {
  return ldr_flip(to_display(test, options.display), to_display(reference, options.display), options.ppd);
}

}  // namespace pem::api
