#pragma once
// Shading of a G-buffer with one uniform glossiness and no visibility term: each covered
// pixel is albedo x PEM_whole(r', g), where PEM_whole is the stack of the whole probe
// (Σ_i PEM_i by linearity); g = 1 is the probe looked up in the mirror direction.
// Uncovered pixels get the background. Shadows weight the per-region PEMs and come on top.
#include <array>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "frame/camera.hpp"
#include "frame/gbuffer_pass.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"
#include "pem/pem_stack.hpp"

namespace pem {

enum class Background { Probe, Transparent, Colour };

struct ShadingOptions {
  // BaseColour (the overrides): albedo x the term at `glossiness`. MetallicRoughness: the
  // model of shading/material_model.hpp; `glossiness` is then unused.
  SurfaceInputs inputs = SurfaceInputs::BaseColour;
  Glossiness glossiness{0.0};
  Degrees rotation{0.0};
  Background background = Background::Probe;
  std::array<float, 3> background_colour{0, 0, 0};
};

// The two built levels of `stack` a lookup at g blends, and the weight of the upper one.
struct LevelBlend {
  const PemLevel* lower = nullptr;
  const PemLevel* upper = nullptr;
  double t = 0.0;
};
Expected<LevelBlend> blend_levels(const PemStack& stack, Glossiness g);

// `probe`: the RGB probe at full resolution (mirror lookups and the background).
Expected<Image> shade_unshadowed(gpu::Context& ctx, const GBuffer& gbuffer, const CameraBasis& camera,
                                 const Image& probe, const PemStack& whole_probe, const ShadingOptions& shading);

}  // namespace pem
