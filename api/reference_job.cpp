#include "reference_job.hpp"

#include <cstdio>
#include <string>

#include "reference_tracer.hpp"
#include "scene_inputs.hpp"
#include "session_probes.hpp"

namespace pem::api {
namespace {

ReferenceMaterial reference_material(MaterialRule rule) {
  switch (rule) {
    case MaterialRule::Model: return ReferenceMaterial::MetallicRoughness;
    case MaterialRule::Lambert: return ReferenceMaterial::Lambert;
    case MaterialRule::Uniform: return ReferenceMaterial::Uniform;
    case MaterialRule::Mirror: return ReferenceMaterial::Mirror;
  }
  return ReferenceMaterial::MetallicRoughness;
}

ReferenceShading reference_shading(const RenderRequest& r, const MaterialShading& material) {
  ReferenceShading s;
  s.material = reference_material(material.rule);
  if (material.rule == MaterialRule::Uniform) s.glossiness = material.glossiness;
  switch (r.reference_model) {
    case ReferenceModel::Gltf: s.model = pem::ReferenceModel::Gltf; break;
    case ReferenceModel::GltfAveragedDiffuse: s.model = pem::ReferenceModel::GltfAveragedDiffuse; break;
    case ReferenceModel::Pem: s.model = pem::ReferenceModel::Pem; break;
  }
  s.background = r.background;
  s.background_colour = r.background_colour;
  return s;
}

}  // namespace

Expected<RenderResult> render_reference_job(const RenderRequest& request, const LoadedProbe& probe, const Scene& scene,
                                            const MaterialShading& material) {
  RenderResult result;
  result.notes = probe.notes;
  for (auto& w : scene.warnings) result.notes.push_back("scene: " + w);
  if (scene.triangle_count() == 0) result.notes.push_back("scene: no triangles; the frame is background only");

  const Camera camera = view_camera(request.camera, scene);
  PEM_TRY(basis, make_camera_basis(camera, request.width, request.height));

  ReferenceOptions options;
  if (request.samples) options.samples = *request.samples;
  if (request.seed) options.seed = *request.seed;
  PEM_TRY(traced, render_reference(scene, probe.image, Degrees{request.probe_rotation_deg}, basis,
                                   reference_shading(request, material), options));
  result.frame = std::move(traced.frame);
  result.noise_rel_rms = traced.noise_rel_rms;
  char note[128];
  std::snprintf(note, sizeof note, "reference: %u samples per pixel, noise_rel_rms %.3g", traced.samples,
                traced.noise_rel_rms);
  result.notes.push_back(note);
  return result;
}

Expected<RenderResult> render_reference_job(const RenderRequest& request) {
  PEM_TRY(probe, read_loaded_probe(request.probe));
  PEM_TRY(scene, load_scene(request.scene));
  return render_reference_job(request, probe, scene, material_shading(request));
}

}  // namespace pem::api
