#include "render_job.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include <glm/geometric.hpp>

#include "frame/background_pass.hpp"
#include "frame/gbuffer_pass.hpp"
#include "frame/gpu_mesh.hpp"
#include "frame/light_culling.hpp"
#include "frame/lit_shading_pass.hpp"
#include "shading/material_model.hpp"
#include "frame/shadow_pass.hpp"
#include "probe/equirect.hpp"
#include "probe/light_spread.hpp"
#include "lighting/probe_lighting.hpp"
#include "scene/default_scene.hpp"
#include "scene/gltf_import.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "probe/default_sky.hpp"
#include "embree_scene.hpp"
#include "presets.hpp"
#include "reference_inputs.hpp"
#include "reference_job.hpp"
#include "region_visibility.hpp"
#include "material_rule.hpp"
#include "render_session.hpp"
#include "session_probes.hpp"
#include "session_scenes.hpp"
#include "scene_inputs.hpp"

namespace pem::api {
namespace {

Direction world_direction(const Direction& probe_direction, Degrees rotation) {
  return world_to_probe(probe_direction, Degrees{-rotation.value});
}

// A light adds nothing where it has no energy or where no visible surface faces its
// region (light_culling.hpp): it gets neither stack lookups nor a shadow map.
struct KeptLights {
  ProbeLighting lighting;
  std::vector<uint32_t> index;  // of each kept light in the full set
  gpu::Buffer tiles;            // which of them each tile needs (light_tiles.glsl)
};

Expected<KeptLights> keep_contributing_lights(gpu::Context& ctx, const ProbeLighting& lighting, const GBuffer& gbuffer,
                                              const CameraBasis& camera, Degrees rotation) {
  PEM_TRY(tiles, lights_reaching_surfaces(ctx, gbuffer, camera, rotation,
                                          light_cones(lighting.lights.lights, lighting.pems.params.base_width)));
  const std::vector<bool>& reaches = tiles.reaches;
  KeptLights kept;
  kept.lighting.lights.requested = lighting.lights.requested;
  kept.lighting.lights.note = lighting.lights.note;
  kept.lighting.pems.params = lighting.pems.params;
  for (size_t i = 0; i < lighting.lights.lights.size(); ++i) {
    const Light& l = lighting.lights.lights[i];
    if (!(l.energy.x > 0 || l.energy.y > 0 || l.energy.z > 0) || !reaches[i]) continue;
    kept.lighting.lights.lights.push_back(l);
    kept.lighting.pems.stacks.push_back(lighting.pems.stacks[i]);
    kept.index.push_back(uint32_t(i));
  }
  kept.lighting.lights.produced = uint32_t(kept.lighting.lights.lights.size());
  PEM_CHECK(name_frame_lights(tiles, kept.index));
  kept.tiles = std::move(tiles.buffer);
  return kept;
}

// The overrides (and a uniform glossiness) shade with the base colour only; otherwise the
// materials' metallic-roughness model applies.
SurfaceInputs surface_inputs(const MaterialShading& m) {
  return m.rule == MaterialRule::Model ? SurfaceInputs::MetallicRoughness : SurfaceInputs::BaseColour;
}

struct GlossinessRange {
  double min = 0.0, max = 0.0;
};

// The PEM levels a frame needs: the uniform g of the overrides, or g = 0 for the diffuse
// term up to the glossiest specular term any material can reach (a roughness texture
// scales the factor down to 0).
GlossinessRange needed_glossiness(const Scene& scene, SurfaceInputs inputs, Glossiness uniform) {
  if (inputs == SurfaceInputs::BaseColour) return {uniform.value, uniform.value};
  GlossinessRange range;
  for (const Material& m : scene.materials) {
    const double least_rough = m.metallic_roughness_texture.valid() ? 0.0 : m.roughness_factor;
    range.max = std::max(range.max, glossiness_from_roughness(least_rough).value);
  }
  return range;
}

void fill_background(Image& frame, const RenderRequest& request) {
  for (uint32_t y = 0; y < frame.height; ++y)
    for (uint32_t x = 0; x < frame.width; ++x) {
      float* p = frame.at(x, y);
      const bool colour = request.background == Background::Colour;
      for (int c = 0; c < 3; ++c) p[c] = colour ? request.background_colour[size_t(c)] : 0.0f;
      p[3] = 0.0f;
    }
}

// VIS_i traced into each kept light's region from the G-buffer's points, with the alpha
// cut-outs the G-buffer applied (the overrides make every surface opaque).
Expected<std::vector<float>> traced_visibility(const Scene& scene, const Image& probe, const std::vector<Light>& lights,
                                               const Image& positions, const Image& normals, SurfaceInputs inputs,
                                               const RenderRequest& request) {
  PEM_CHECK(reference::check_scene(scene));
  PEM_TRY(geometry, reference::EmbreeScene::build(scene, inputs == SurfaceInputs::MetallicRoughness));
  reference::RegionVisibilityOptions options;
  options.samples = request.visibility_samples;
  return reference::region_visibility(geometry, probe, Degrees{request.probe_rotation_deg}, lights,
                                      {&positions, &normals}, options);
}

// Appends the time since the previous mark (or since construction) as the named stage.
class StageClock {
 public:
  explicit StageClock(std::vector<StageTime>& out) : out_(out), last_(std::chrono::steady_clock::now()) {}
  void mark(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTime>& out_;
  std::chrono::steady_clock::time_point last_;
};

// The probe and the stacks of `lighting` on the device, packed for the shading options'
// glossiness range: uploaded once, then from the session while it keeps them.
Expected<std::shared_ptr<const DeviceLighting>> device_lighting(RenderSession& session, const Image& probe,
                                                                const std::string& lighting_key,
                                                                const ProbeLighting& lighting,
                                                                const ShadingOptions& shading) {
  const std::string key = lighting_key + "/shaded=" + std::to_string(shading.min_glossiness) + "," +
                          std::to_string(shading.max_glossiness);
  return session.device_lighting().get_or_build(
      key, [&]() -> Expected<std::pair<std::shared_ptr<const DeviceLighting>, size_t>> {
        PEM_TRY(uploaded, upload_lighting(session.gpu(), probe, lighting, shading.min_glossiness, shading.max_glossiness));
        const size_t bytes = uploaded.bytes();
        return std::pair<std::shared_ptr<const DeviceLighting>, size_t>(
            std::make_shared<DeviceLighting>(std::move(uploaded)), bytes);
      });
}

Expected<RenderResult> render_traced(RenderSession& session, const RenderRequest& request, const LoadedProbe& probe) {
  PEM_TRY(loaded_scene, session_scene(session, request.scene, request.material_override));
  return render_reference_job(request, probe, loaded_scene->scene, material_shading(request));
}

Expected<RenderResult> render_on_device(RenderSession& session, const RenderRequest& request, const LoadedProbe& probe) {
  gpu::Context& ctx = session.gpu();
  RenderResult result;
  StageClock clock(result.stages);
  const Image& probe_image = probe.image;
  result.notes.insert(result.notes.end(), probe.notes.begin(), probe.notes.end());
  const std::string scene_id = scene_cache_key(request.scene, request.material_override);
  PEM_TRY(loaded_scene, session_scene(session, request.scene, request.material_override));
  clock.mark("scene");
  const Scene& scene = loaded_scene->scene;
  for (auto& w : scene.warnings) result.notes.push_back("scene: " + w);

  const Camera camera = view_camera(request.camera, scene);
  PEM_TRY(basis, make_camera_basis(camera, request.width, request.height));

  if (scene.triangle_count() == 0) {
    result.notes.push_back("scene: no triangles; the frame is background only");
    if (request.background == Background::Probe) {
      PEM_TRY(frame, render_background(ctx, probe_image, Degrees{request.probe_rotation_deg}, basis));
      result.frame = std::move(frame);
    } else {
      result.frame = Image::make(request.width, request.height, 4);
      fill_background(result.frame, request);
    }
    return result;
  }

  const GpuMesh& mesh = loaded_scene->mesh;
  PEM_TRY(pass, session.gbuffer_pass());
  const MaterialShading material = material_shading(request);
  const SurfaceInputs inputs = surface_inputs(material);
  PEM_TRY(gbuffer, pass->render(mesh, basis, inputs));
  clock.mark("gbuffer");
  ShadingOptions shading;
  shading.inputs = inputs;
  shading.glossiness = material.glossiness;
  shading.rotation = Degrees{request.probe_rotation_deg};
  shading.background = request.background;
  shading.background_colour = request.background_colour;
  shading.depth_bounds = session.uses_depth_bounds();
  if (inputs == SurfaceInputs::BaseColour && shading.glossiness.value >= 1.0) {
    // The mirror reads the probe itself in r: no regions, stacks or shadows.
    PEM_TRY(device, device_lighting(session, probe_image, probe.pixel_hash.hex() + "/probe", ProbeLighting{}, shading));
    PEM_TRY(frame, shade_lit(ctx, gbuffer, basis, *device, ShadowMaps{}, shading));
    clock.mark("shading");
    result.frame = std::move(frame);
    result.notes.push_back("shading: mirror lookups in the probe, without visibility");
    return result;
  }

  ProbeLightingParams params;
  params.lights = request_lights(request);
  params.split = request.light_split;
  params.pem.base_width = request.pem_width.value_or(256);
  params.pem.filter = request.pem_filter.value_or(PemFilter::Fast);
  const GlossinessRange range = needed_glossiness(scene, inputs, shading.glossiness);
  shading.min_glossiness = range.min;
  shading.max_glossiness = range.max;
  params.pem.min_glossiness = session.builds_every_pem_level() ? 0.0 : range.min;
  params.pem.max_glossiness = session.builds_every_pem_level() ? 1.0 : range.max;
  const std::string lighting_key = lighting_cache_key(probe.pixel_hash, params);
  bool stacks_built = false;
  PEM_TRY(built, session.lighting().get(ctx, probe_image, lighting_key, params, &stacks_built));
  result.pem_cache_hit = !stacks_built;
  clock.mark("lighting");
  if (!built->lights.note.empty()) result.notes.push_back("lights: " + built->lights.note);
  const size_t produced = built->lights.lights.size();
  PEM_TRY(kept, keep_contributing_lights(ctx, *built, gbuffer, basis, shading.rotation));
  const ProbeLighting& lighting = kept.lighting;
  clock.mark("light culling");
  if (lighting.lights.lights.size() < produced)
    result.notes.push_back("lights: " + std::to_string(produced - lighting.lights.lights.size()) + " of " +
                           std::to_string(produced) + " add nothing to the visible surfaces and are skipped");

  std::string kept_key = lighting_key + "/kept=";
  for (uint32_t i : kept.index) kept_key += std::to_string(i) + ",";
  PEM_TRY(device, device_lighting(session, probe_image, kept_key, lighting, shading));

  if (request.visibility == VisibilitySource::RayTraced) {
    PEM_TRY(positions, download_target(gbuffer.targets.colors[0]));
    PEM_TRY(normals, download_target(gbuffer.targets.colors[1]));
    PEM_TRY(traced, traced_visibility(scene, probe_image, lighting.lights.lights, positions, normals, inputs, request));
    clock.mark("traced visibility");
    PEM_TRY(frame, shade_lit(ctx, gbuffer, basis, *device, ShadowMaps{}, shading, &traced, &kept.tiles));
    clock.mark("shading");
    result.frame = std::move(frame);
    result.notes.push_back("shading: " + std::to_string(lighting.lights.lights.size()) +
                           " lights with ray-traced visibility, " + std::to_string(request.visibility_samples) +
                           " rays per light and pixel");
    return result;
  }

  const uint32_t map_size = request_shadow_map_size(request);
  const std::string shadow_key = kept_key + "/rotation=" + std::to_string(request.probe_rotation_deg) + "/" +
                                 scene_id + "/size=" + std::to_string(map_size) + "/inputs=" + std::to_string(int(inputs)) +
                                 (session.uses_depth_bounds() ? "/bounds" : "");
  PEM_TRY(maps, session.shadows().get_or_build(shadow_key, [&]() -> Expected<std::pair<std::shared_ptr<const ShadowMaps>, size_t>> {
    std::vector<glm::dvec3> toward;
    for (const Light& l : lighting.lights.lights) toward.push_back(world_direction(l.direction, shading.rotation));
    PEM_TRY(rendered, render_shadow_maps(ctx, mesh, toward, map_size, inputs, session.uses_depth_bounds()));
    rendered.spread = radiance_weighted_spreads(probe_image, lighting.lights.lights);
    size_t bytes = 0;
    for (const gpu::Buffer& b : rendered.depths) bytes += size_t(b.size());
    for (const gpu::Buffer& b : rendered.bounds) bytes += size_t(b.size());
    return std::pair<std::shared_ptr<const ShadowMaps>, size_t>(std::make_shared<ShadowMaps>(std::move(rendered)), bytes);
  }));
  clock.mark("shadow maps");
  PEM_TRY(frame, shade_lit(ctx, gbuffer, basis, *device, *maps, shading, nullptr, &kept.tiles));
  clock.mark("shading");
  result.frame = std::move(frame);
  result.notes.push_back("shading: " + std::to_string(lighting.lights.lights.size()) +
                         " lights with shadow maps of " + std::to_string(map_size) + "^2");
  return result;
}

}  // namespace

Expected<RenderResult> render(RenderSession& session, const RenderRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  PEM_TRY(probe, session_probe(session, request.probe));
  const double probe_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto result = render(session, request, *probe);
  if (result.ok()) result->stages.insert(result->stages.begin(), StageTime{"probe", probe_seconds});
  return result;
}

Expected<RenderResult> render(RenderSession& session, const RenderRequest& request, const LoadedProbe& probe) {
  // The request's Vulkan calls run on this thread (the layer reports on the calling thread).
  gpu::ValidationScope scope;
  auto result = request.quality == Quality::Reference ? render_traced(session, request, probe)
                                                      : render_on_device(session, request, probe);
  if (result.ok()) result->validation = scope.messages();
  return result;
}

Expected<RenderResult> render(gpu::Context& ctx, const RenderRequest& request) {
  PEM_TRY(session, RenderSession::create(ctx));
  return render(*session, request);
}

Expected<std::vector<uint8_t>> encode_output(const Image& frame, const OutputOptions& output, Background background,
                                             std::vector<std::pair<std::string, std::string>> text) {
  EncodeOptions options;
  options.text = std::move(text);
  options.format = output.format;
  options.exr_half = output.half;
  options.png_bit_depth = output.bit_depth;
  if (output.format == ImageFormat::Exr) return encode_image(frame, options);
  Image display = to_display(frame, output.display);
  if (background != Background::Transparent && display.channels == 4) {
    Image rgb = Image::make(display.width, display.height, 3);
    for (size_t i = 0, n = size_t(display.width) * display.height; i < n; ++i)
      for (size_t c = 0; c < 3; ++c) rgb.pixels[i * 3 + c] = display.pixels[i * 4 + c];
    display = std::move(rgb);
  }
  return encode_image(display, options);
}

}  // namespace pem::api
