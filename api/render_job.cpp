#include "render_job.hpp"

#include "frame/background_pass.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "probe/default_sky.hpp"
#include "probe/probe_validation.hpp"

namespace pem::api {
namespace {

// Without a scene camera or an explicit one: eye height above a ground at y = 0,
// looking slightly down toward the origin.
Camera default_camera() { return Camera{{0.0, 1.2, 5.0}, {0.0, 0.5, 0.0}, {0.0, 1.0, 0.0}, 40.0}; }

Expected<LoadedProbe> load_probe(const std::string& probe) {
  if (probe == "default") {
    LoadedProbe p;
    p.image = make_default_sky();
    p.info.width = p.image.width;
    p.info.height = p.image.height;
    p.info.notes.push_back("probe: built-in procedural sky with a sun");
    return p;
  }
  return read_probe(probe);
}

void fill_background(Image& frame, const RenderRequest& request) {
  for (uint32_t y = 0; y < frame.height; ++y)
    for (uint32_t x = 0; x < frame.width; ++x) {
      float* p = frame.at(x, y);
      const bool colour = request.background == BackgroundMode::Colour;
      for (int c = 0; c < 3; ++c) p[c] = colour ? request.background_colour[size_t(c)] : 0.0f;
      p[3] = 0.0f;
    }
}

}  // namespace

Expected<RenderResult> render(gpu::Context& ctx, const RenderRequest& request) {
  if (request.scene != "default")
    return make_error(ErrorCode::Unsupported, "rendering glTF scenes is not implemented yet (scene: " +
                                                  request.scene + "); use \"scene\": \"default\"");
  RenderResult result;
  PEM_TRY(loaded, load_probe(request.probe));
  for (auto& note : loaded.info.notes) result.notes.push_back(note);
  // Rotation is applied to lookup directions, never by resampling the probe.
  PEM_TRY(probe, validate_probe(std::move(loaded.image), ProbeValidationOptions{}));
  if (probe.report.negative_clamped > 0)
    result.notes.push_back(std::to_string(probe.report.negative_clamped) + " negative probe values clamped to 0");
  result.notes.push_back("scene: the built-in default scene is empty for now; the frame is background only");

  PEM_TRY(basis, make_camera_basis(request.camera.value_or(default_camera()), request.width, request.height));
  if (request.background == BackgroundMode::Probe) {
    PEM_TRY(frame, render_background(ctx, probe.image, Degrees{request.probe_rotation_deg}, basis));
    result.frame = std::move(frame);
  } else {
    result.frame = Image::make(request.width, request.height, 4);
    fill_background(result.frame, request);
  }
  return result;
}

Expected<std::vector<uint8_t>> encode_output(const Image& frame, const OutputOptions& output,
                                             BackgroundMode background) {
  EncodeOptions options;
  options.format = output.format;
  options.exr_half = output.half;
  options.png_bit_depth = output.bit_depth;
  if (output.format == ImageFormat::Exr) return encode_image(frame, options);
  Image display = to_display(frame, output.display);
  if (background != BackgroundMode::Transparent && display.channels == 4) {
    Image rgb = Image::make(display.width, display.height, 3);
    for (size_t i = 0, n = size_t(display.width) * display.height; i < n; ++i)
      for (size_t c = 0; c < 3; ++c) rgb.pixels[i * 3 + c] = display.pixels[i * 4 + c];
    display = std::move(rgb);
  }
  return encode_image(display, options);
}

}  // namespace pem::api
