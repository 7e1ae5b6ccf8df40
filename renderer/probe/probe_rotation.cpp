#include "probe/probe_rotation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "probe/equirect.hpp"

namespace pem {
namespace {

// A shift this close to whole texels is taken as exact: it covers the rounding of
// R x W / 360 many times over, and a millionth of a texel is no visible move.
constexpr double kWholeTexelTolerance = 1e-6;

Image shift_columns(const Image& probe, int64_t shift) {
  Image out = Image::make(probe.width, probe.height, 3);
  const auto w = static_cast<int64_t>(probe.width);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const auto src = static_cast<uint32_t>(((x + shift) % w + w) % w);
      std::copy_n(probe.at(src, y), 3, out.at(x, y));
    }
  return out;
}

Image resample_bilinear(const Image& probe, Degrees rotation) {
  // A turn about +Y keeps every row and moves u by the same amount in all of them, so the
  // lookup is found once per column (on the equator) and v stays on the row's centre,
  // which also keeps rows from blending through the rounding of acos.
  std::vector<double> source_u(probe.width);
  for (uint32_t x = 0; x < probe.width; ++x)
    source_u[x] = direction_to_uv(world_to_probe(uv_to_direction({(x + 0.5) / probe.width, 0.5}), rotation)).x;
  Image out = Image::make(probe.width, probe.height, 3);
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const glm::dvec3 v = sample_bilinear(probe, {source_u[x], (y + 0.5) / probe.height});
      float* q = out.at(x, y);
      q[0] = float(v.r);
      q[1] = float(v.g);
      q[2] = float(v.b);
    }
  return out;
}

}  // namespace

RotatedProbe rotate_probe(Image probe, Degrees rotation) {
  assert(!probe.empty() && probe.channels == 3 && std::isfinite(rotation.value));
  // Reduce first so that huge angles keep their precision in the shift and in sin/cos.
  const Degrees reduced{std::fmod(rotation.value, 360.0)};
  // world_to_probe turns phi by +R, i.e. u by R/360: texel i reads texel i + R W / 360.
  const double shift = reduced.value * probe.width / 360.0;
  const double whole = std::round(shift);
  if (std::abs(shift - whole) > kWholeTexelTolerance)
    return {resample_bilinear(probe, reduced), RotationResampling::Bilinear};
  const auto texels = static_cast<int64_t>(whole) % static_cast<int64_t>(probe.width);
  if (texels == 0) return {std::move(probe), RotationResampling::None};
  return {shift_columns(probe, texels), RotationResampling::ExactShift};
}

}  // namespace pem
