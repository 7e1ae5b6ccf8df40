#include "reference_job.hpp"

#include <cstdio>
#include <string>

#include "reference_tracer.hpp"
#include "scene_inputs.hpp"

namespace pem::api {
namespace {

// The material rules of the PEM render: the mirror override wins, then a request's
// glossiness, then the Lambert override; otherwise the glTF model.
ReferenceShading reference_shading(const RenderRequest& r) {
  ReferenceShading s;
  if (r.material_override == MaterialOverride::Mirror) {
    s.material = ReferenceMaterial::Mirror;
  } else if (r.glossiness) {
    s.material = ReferenceMaterial::Uniform;
    s.glossiness = Glossiness{*r.glossiness};
  } else if (r.material_override == MaterialOverride::Lambert) {
    s.material = ReferenceMaterial::Lambert;
  }
  s.background = r.background == BackgroundMode::Probe         ? ReferenceBackground::Probe
                 : r.background == BackgroundMode::Transparent ? ReferenceBackground::Transparent
                                                               : ReferenceBackground::Colour;
  s.background_colour = r.background_colour;
  return s;
}

}  // namespace

Expected<RenderResult> render_reference_job(const RenderRequest& request) {
  RenderResult result;
  PEM_TRY(probe_image, load_valid_probe(request.probe, result.notes));
  PEM_TRY(scene, load_scene(request.scene));
  for (auto& w : scene.warnings) result.notes.push_back("scene: " + w);
  if (scene.triangle_count() == 0) result.notes.push_back("scene: no triangles; the frame is background only");

  const Camera camera = view_camera(request.camera, scene);
  PEM_TRY(basis, make_camera_basis(camera, request.width, request.height));

  ReferenceOptions options;
  if (request.samples) options.samples = *request.samples;
  PEM_TRY(traced, render_reference(scene, probe_image, Degrees{request.probe_rotation_deg}, basis,
                                   reference_shading(request), options));
  result.frame = std::move(traced.frame);
  result.noise_rel_rms = traced.noise_rel_rms;
  char note[128];
  std::snprintf(note, sizeof note, "reference: %u samples per pixel, noise_rel_rms %.3g", traced.samples,
                traced.noise_rel_rms);
  result.notes.push_back(note);
  return result;
}

}  // namespace pem::api
