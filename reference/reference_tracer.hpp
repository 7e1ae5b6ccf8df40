#pragma once
// The reference tracer: per pixel, the exact integral the PEM method approximates,
// ∫ L_env(ω) V(x, ω) lobe(ω) dω for each material term (spec/conventions.md, "Reflection
// model"), estimated on the CPU by multiple importance sampling of the environment
// (luminance × solid angle) and of the cos^s lobe, with Embree visibility. It needs no GPU
// and measures the PEM renderer's speed–accuracy trade against ground truth.
#include <array>
#include <cstdint>

#include "core/expected.hpp"
#include "core/units.hpp"
#include "frame/camera.hpp"
#include "core/background.hpp"
#include "image/image.hpp"
#include "scene/scene.hpp"
#include "scene/texture_sampler.hpp"

namespace pem {

enum class ReferenceMaterial {
  MetallicRoughness,  // glTF: diffuse + specular terms, emission, normal maps, alpha cut-outs, unlit
  Lambert,            // "material_override": "lambert"
  Mirror,             // "material_override": "mirror": a white mirror
  Uniform,            // the request's "glossiness": albedo × the lobe at that g, opaque, no Fresnel
};

// What a metallic-roughness material integrates: the glTF 2.0 specification's BRDF
// (reference/gltf_brdf.hpp), or the PEM renderer's own lobes (cos^s lobes with split-sum
// weights, docs/materials.md), which isolates the PEM method's error from its material model's.
// GltfAveragedDiffuse is the step between: glTF's BRDF with the diffuse dimmed by its
// average under Fresnel, as the renderer's diffuse weight is, so the material model's error
// splits into that and the lobes (docs/materials.md, "Decomposition").
enum class ReferenceModel { Gltf, GltfAveragedDiffuse, Pem };

struct ReferenceShading {
  ReferenceMaterial material = ReferenceMaterial::MetallicRoughness;
  ReferenceModel model = ReferenceModel::Gltf;  // MetallicRoughness only
  Glossiness glossiness{0.0};  // ReferenceMaterial::Uniform only, in [0, 1]
  Background background = Background::Probe;
  std::array<float, 3> background_colour{0, 0, 0};
};

struct ReferenceOptions {
  // Per pixel and material term; each sample draws one direction from each strategy.
  // Rounded up to even: two independent halves estimate the noise.
  uint32_t samples = 256;
  uint64_t seed = 1;
  uint32_t threads = 0;  // 0: std::thread::hardware_concurrency()
  // BeforeFiltering is the GPU's and the conventions' order; AfterFiltering reproduces
  // Blender Cycles, to compare with images it rendered.
  SrgbDecode srgb_decode = SrgbDecode::BeforeFiltering;
};

struct ReferenceFrame {
  Image frame;             // RGBA, radiance in the probe's units, alpha = coverage (1 or 0)
  uint32_t samples = 0;    // per pixel and term, as used
  // RMS(a − b) / 2 / mean(frame) over covered pixels and RGB, a and b the two halves'
  // frames (as ../reference/README.md estimates its own noise); 0 without covered light.
  double noise_rel_rms = 0.0;
};

// Errors (InvalidArgument): a probe that is empty, not RGB/RGBA, not finite or negative; a
// camera basis without pixels; samples < 2; a glossiness outside [0, 1]; a scene whose
// vertex arrays, indices, primitives or materials do not fit together.
// An empty scene renders the background only.
Expected<ReferenceFrame> render_reference(const Scene& scene, const Image& probe, Degrees rotation,
                                          const CameraBasis& camera, const ReferenceShading& shading,
                                          const ReferenceOptions& options);

}  // namespace pem
