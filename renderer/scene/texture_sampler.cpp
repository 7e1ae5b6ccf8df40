#include "scene/texture_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

namespace pem {
namespace {

int wrap_texel(int i, int n, Sampler::Wrap mode) {
  if (mode == Sampler::Wrap::Clamp) return std::clamp(i, 0, n - 1);
  if (mode == Sampler::Wrap::Mirror) {
    const int period = 2 * n;
    const int m = ((i % period) + period) % period;
    return m < n ? m : period - 1 - m;
  }
  return ((i % n) + n) % n;
}

glm::vec4 decode_rgb(glm::vec4 c) { return {srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), c.a}; }

glm::vec4 fetch_texel(const Texture& t, int x, int y, bool decode) {
  const int w = int(t.width), h = int(t.height);
  x = wrap_texel(x, w, t.sampler.wrap_s);
  y = wrap_texel(y, h, t.sampler.wrap_t);
  const uint8_t* p = t.rgba8.data() + (size_t(y) * t.width + size_t(x)) * 4;
  const glm::vec4 c(p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f, p[3] / 255.0f);
  return decode ? decode_rgb(c) : c;
}

// Texel coordinates far outside the image carry no sub-texel precision in float anyway;
// bounding them keeps the integer conversion defined (NaN becomes 0).
int texel_index(float f) {
  constexpr float kBound = 1 << 30;
  return std::isnan(f) ? 0 : int(std::clamp(f, -kBound, kBound));
}

}  // namespace

float srgb_to_linear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

glm::vec4 sample_texture(const Texture& t, glm::vec2 uv, SrgbDecode decode) {
  const bool per_texel = t.srgb && decode == SrgbDecode::BeforeFiltering;
  const bool after = t.srgb && decode == SrgbDecode::AfterFiltering;
  const glm::vec2 f = uv * glm::vec2(float(t.width), float(t.height)) - 0.5f;
  if (t.sampler.mag_filter == Sampler::Filter::Nearest)
    return fetch_texel(t, texel_index(std::floor(f.x + 0.5f)), texel_index(std::floor(f.y + 0.5f)), t.srgb);
  const glm::vec2 f0 = glm::floor(f);
  const glm::vec2 w = f - f0;
  const int x = texel_index(f0.x), y = texel_index(f0.y);
  const glm::vec4 top = glm::mix(fetch_texel(t, x, y, per_texel), fetch_texel(t, x + 1, y, per_texel), w.x);
  const glm::vec4 bottom =
      glm::mix(fetch_texel(t, x, y + 1, per_texel), fetch_texel(t, x + 1, y + 1, per_texel), w.x);
  const glm::vec4 c = glm::mix(top, bottom, w.y);
  return after ? decode_rgb(c) : c;
}

glm::vec4 sample_texture_ref(const Scene& scene, const TextureRef& ref, glm::vec2 uv0, glm::vec2 uv1,
                             SrgbDecode decode) {
  if (!ref.valid()) return glm::vec4(1.0f);
  const glm::vec3 uv = ref.uv_transform * glm::vec3(ref.texcoord == 1 ? uv1 : uv0, 1.0f);
  return sample_texture(scene.textures[size_t(ref.texture)], glm::vec2(uv), decode);
}

}  // namespace pem
