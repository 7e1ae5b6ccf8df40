#pragma once
// The CPU twin of shaders/texture_sampling.glsl: bilinear between texel centres (nearest
// where the sampler's magnifying filter says), no mipmaps, the glTF wrap modes, sRGB decoded
// per texel before filtering. glTF UV (0, 0) is the image's top-left corner, row 0.
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "scene/scene.hpp"

namespace pem {

// The exact piecewise sRGB decoding curve.
float srgb_to_linear(float c);

// When sRGB texels are decoded. The GPU (as a hardware sRGB format) decodes every texel
// before filtering, as the conventions want; Blender Cycles filters the stored 8-bit values
// and decodes the result, and the ../reference images were rendered that way.
enum class SrgbDecode { BeforeFiltering, AfterFiltering };

// `texture` must hold width × height RGBA8 texels (width, height > 0).
glm::vec4 sample_texture(const Texture& texture, glm::vec2 uv, SrgbDecode decode = SrgbDecode::BeforeFiltering);

// The texture `ref` names, at its texcoord set after KHR_texture_transform; (1, 1, 1, 1)
// where the material has no such texture, as a factor that leaves the product unchanged.
glm::vec4 sample_texture_ref(const Scene& scene, const TextureRef& ref, glm::vec2 uv0, glm::vec2 uv1,
                             SrgbDecode decode = SrgbDecode::BeforeFiltering);

}  // namespace pem
