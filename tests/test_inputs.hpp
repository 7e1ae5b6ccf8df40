#pragma once
// Inputs several test files build the same way.
#include <cstdint>
#include <random>
#include <span>
#include <string>

#include <glm/geometric.hpp>

#include "image/image.hpp"
#include "probe/equirect.hpp"

namespace pem::testing {

// A smooth environment: a few broad lobes over a gradient, smooth at every scale the PEM
// levels resolve (for lookup accuracy).
inline Image smooth_probe(uint32_t width) {
  Image probe = Image::make(width, width / 2, 3);
  const Direction a = glm::normalize(Direction{0.3, 0.8, -0.5}), b = glm::normalize(Direction{-0.6, -0.2, 0.7});
  for (uint32_t y = 0; y < probe.height; ++y)
    for (uint32_t x = 0; x < probe.width; ++x) {
      const Direction d = uv_to_direction({(x + 0.5) / probe.width, (y + 0.5) / probe.height});
      const double la = std::exp(4.0 * (glm::dot(d, a) - 1.0)), lb = std::exp(2.0 * (glm::dot(d, b) - 1.0));
      float* p = probe.at(x, y);
      p[0] = float(0.5 + 0.3 * d.y + 3.0 * la + 1.0 * lb);
      p[1] = float(0.6 + 0.2 * d.y + 2.0 * la + 1.5 * lb);
      p[2] = float(0.8 + 0.1 * d.y + 1.0 * la + 2.0 * lb);
    }
  return probe;
}

// A dim sky (0.01) and a 2 x 2-texel sun of 2e4 whose first texel holds direction `sun`.
inline Image sun_probe(uint32_t width, const Direction& sun) {
  Image probe = Image::make(width, width / 2, 3, 0.01f);
  const glm::dvec2 uv = direction_to_uv(glm::normalize(sun));
  const auto x = uint32_t(uv.x * width), y = uint32_t(uv.y * (width / 2));
  for (uint32_t dy = 0; dy < 2; ++dy)
    for (uint32_t dx = 0; dx < 2; ++dx)
      for (int c = 0; c < 3; ++c) probe.at(x + dx, y + dy)[c] = 2e4f;
  return probe;
}

// An RGB image of independent uniform values in [0, max), the same for a seed.
inline Image random_rgb(uint32_t width, uint32_t height, uint32_t seed, float max = 1.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(0.0f, max);
  Image img = Image::make(width, height, 3);
  for (float& v : img.pixels) v = value(rng);
  return img;
}

// RFC 4648 base64, for data: URIs in generated glTF files.
inline std::string base64(std::span<const uint8_t> bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < bytes.size() ? uint32_t(bytes[i + 1]) << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t(bytes[i + 2]) : 0);
    out += kAlphabet[n >> 18 & 63];
    out += kAlphabet[n >> 12 & 63];
    out += i + 1 < bytes.size() ? kAlphabet[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

}  // namespace pem::testing
