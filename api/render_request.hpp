#pragma once
// The render request: one JSON schema for the command line and the service. Parsing is
// strict: an unknown field is an error naming it (metadata fields `name`, `reference`,
// `pose` and any `x-...` are ignored), and each field error gives its JSON path.
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/expected.hpp"
#include "frame/camera.hpp"
#include "core/background.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "pem/pem_levels.hpp"
#include "probe/median_cut.hpp"

namespace pem::api {

enum class Quality { Draft, Balanced, High, Reference };
enum class MaterialOverride { None, Lambert, Mirror };
// Where VIS_i comes from: each light's soft shadow map, or rays traced into the light's
// region (reference/region_visibility.hpp), which isolates the shadow maps' share of the
// error (docs/quality.md, "Error decomposition"). The tracer quality ignores it.
enum class VisibilitySource { ShadowMaps, RayTraced };
// What "quality": "reference" integrates for materials without an override: the glTF 2.0
// specification's BRDF ("gltf"), or the PEM renderer's own lobes ("pem"), which leaves only
// the PEM method's error in a comparison (docs/materials.md); "gltf_averaged_diffuse" is the
// step between (pem::ReferenceModel), for the decomposition.
enum class ReferenceModel { Gltf, GltfAveragedDiffuse, Pem };

struct OutputOptions {
  ImageFormat format = ImageFormat::Png;
  DisplayOptions display;  // PNG only: exposure and tone curve
  int bit_depth = 8;       // PNG: 8 or 16
  bool half = false;       // EXR: half floats
};

struct RenderRequest {
  std::string scene = "default";  // a glTF/GLB path, or "default"
  std::string probe = "default";  // an .hdr/.exr path, or "default"
  double probe_rotation_deg = 0.0;
  std::optional<Camera> camera;   // absent: the scene's camera, else an automatic view
  uint32_t width = 512;
  uint32_t height = 512;
  Quality quality = Quality::Balanced;
  std::optional<uint32_t> lights;
  // How the median cut places its boundaries: the variance-minimising split measured lower
  // image error on every public case (docs/quality.md).
  SplitMethod light_split = SplitMethod::MinVariance;
  std::optional<uint32_t> shadow_map_size;
  std::optional<uint32_t> pem_width;
  std::optional<PemFilter> pem_filter;
  std::optional<uint32_t> samples;  // reference quality only
  // Reference quality only: the tracer's random sequence. Renders with different seeds are
  // independent estimates, so one can be the other's truth or measure its noise.
  std::optional<uint32_t> seed;
  ReferenceModel reference_model = ReferenceModel::Gltf;  // reference quality only
  // "visibility": "shadow_maps" | "ray_traced"; "visibility_samples": rays per light and
  // pixel for "ray_traced", 1..4096.
  VisibilitySource visibility = VisibilitySource::ShadowMaps;
  uint32_t visibility_samples = 64;
  MaterialOverride material_override = MaterialOverride::None;
  std::optional<double> glossiness;
  Background background = Background::Probe;
  std::array<float, 3> background_colour{0, 0, 0};
  OutputOptions output;
};

struct RequestLimits {
  uint32_t max_width = 8192;
  uint32_t max_height = 8192;
  uint64_t max_pixels = 8192ull * 8192ull;
};

Expected<RenderRequest> parse_render_request(const nlohmann::json& json, const RequestLimits& limits = {});
Expected<RenderRequest> parse_render_request_text(const std::string& text, const RequestLimits& limits = {});

// Resolves relative scene and probe paths against `base` ("default" stays as it is).
RenderRequest resolve_paths(RenderRequest request, const std::filesystem::path& base);

// The same for requests from outside (the service): each path, normalised and with its
// symlinks followed, must lie under `root`, else an InvalidArgument naming the field
// (`scene`, `probe`). The paths come back in that resolved form.
Expected<RenderRequest> resolve_paths_within(RenderRequest request, const std::filesystem::path& base,
                                             const std::filesystem::path& root);

// One path from outside (a golden image, an output), confined the same way; the error
// names `field`.
Expected<std::filesystem::path> resolve_path_within(const std::string& path, const std::filesystem::path& base,
                                                    const std::filesystem::path& root, const std::string& field);

}  // namespace pem::api
