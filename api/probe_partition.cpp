#include <algorithm>

#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "probe/equirect.hpp"
#include "probe_query.hpp"

namespace pem::api {
namespace {

void mark(Image& img, int x, int y, glm::vec3 colour) {
  if (x < 0 || y < 0 || x >= int(img.width) || y >= int(img.height)) return;
  float* p = img.at(uint32_t(x), uint32_t(y));
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
}

Image partition_picture(const Image& probe, double mean_luminance, const LightSet& set) {
  DisplayOptions display;
  display.exposure = float(0.5 / std::max(mean_luminance, 1e-30));
  Image img = to_display(probe, display);
  const glm::vec3 red(1, 0, 0), green(0, 1, 0);
  for (const auto& light : set.lights) {
    const auto& r = light.rect;
    for (uint32_t x = r.x0; x < r.x1; ++x) {
      mark(img, int(x), int(r.y0), red);
      mark(img, int(x), int(r.y1) - 1, red);
    }
    for (uint32_t y = r.y0; y < r.y1; ++y) {
      mark(img, int(r.x0), int(y), red);
      mark(img, int(r.x1) - 1, int(y), red);
    }
  }
  for (const auto& light : set.lights) {
    const auto uv = direction_to_uv(light.direction);
    const int cx = int(uv.x * probe.width), cy = int(uv.y * probe.height);
    for (int d = -3; d <= 3; ++d) {
      mark(img, cx + d, cy, green);
      mark(img, cx, cy + d, green);
    }
  }
  return img;
}

}  // namespace

Expected<std::vector<uint8_t>> partition_png(const LoadedProbe& probe, const LightSet& lights) {
  EncodeOptions png;
  png.format = ImageFormat::Png;
  return encode_image(partition_picture(probe.image, probe.info.mean_luminance, lights), png);
}

}  // namespace pem::api
