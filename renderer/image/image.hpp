#pragma once
// A linear float image held on the host: row 0 at the top, channels interleaved.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace pem {

struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 0;  // 3 (RGB) or 4 (RGBA, alpha = coverage)
  std::vector<float> pixels;

  static Image make(uint32_t width, uint32_t height, uint32_t channels, float fill = 0.0f) {
    return Image{width, height, channels, std::vector<float>(std::size_t(width) * height * channels, fill)};
  }
  std::size_t index(uint32_t x, uint32_t y) const { return (std::size_t(y) * width + x) * channels; }
  float* at(uint32_t x, uint32_t y) { return pixels.data() + index(x, y); }
  const float* at(uint32_t x, uint32_t y) const { return pixels.data() + index(x, y); }
  glm::vec3 rgb(uint32_t x, uint32_t y) const {
    const float* p = at(x, y);
    return {p[0], p[1], p[2]};
  }
  bool empty() const { return width == 0 || height == 0; }
};

}  // namespace pem
