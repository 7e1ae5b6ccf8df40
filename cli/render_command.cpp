#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/json_text.hpp"
#include "device.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "shell.hpp"

namespace pem::cli {
namespace {

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", seconds);
  return text;
}

constexpr const char* kRenderFooter =
    "Flags override the request file. With neither scene nor probe it renders the\n"
    "built-in defaults. The output format follows each file's extension. --samples sets\n"
    "the samples per pixel of --quality reference (the CPU path tracer; default 256).\n"
    "--visibility ray_traced replaces the shadow maps by rays traced into each light's\n"
    "region, --visibility-samples per light and pixel (default 64).";

Expected<nlohmann::json> read_request_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open request file " + path);
  std::stringstream text;
  text << in.rdbuf();
  return parse_json(text.str(), path);
}

Expected<ImageFormat> format_of(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  if (ext == ".png" || ext == ".PNG") return ImageFormat::Png;
  if (ext == ".exr" || ext == ".EXR") return ImageFormat::Exr;
  return make_error(ErrorCode::InvalidArgument, "output " + path.string() + ": extension must be .png or .exr");
}

// The flags as given; numbers stay doubles so that the request parser, the one
// validator, judges them as it judges the file.
struct Flags {
  std::string request_path, device;
  std::vector<std::string> outputs;
  std::optional<std::string> scene, probe, quality, visibility, tonemap;
  std::vector<double> size, camera;
  std::optional<double> yfov, exposure, lights, rotation, bit_depth, samples, seed, visibility_samples;
  bool half = false;
};

void add_flags(CLI::App& app, Flags& f) {
  app.add_option("--request", f.request_path, "render request JSON (api/render_request.hpp)");
  app.add_option("--scene", f.scene, "glTF/GLB file, or default");
  app.add_option("--probe", f.probe, ".hdr/.exr probe, or default");
  app.add_option("--rotation", f.rotation, "probe rotation, degrees");
  app.add_option("--size", f.size, "frame size WxH")->delimiter('x')->expected(2);
  app.add_option("--quality", f.quality, "draft, balanced, high or reference");
  app.add_option("--lights", f.lights, "lights from the median cut");
  app.add_option("--samples", f.samples, "samples per pixel of --quality reference");
  app.add_option("--seed", f.seed, "the tracer's random sequence for --quality reference (default 1)");
  app.add_option("--visibility", f.visibility, "shadow_maps or ray_traced");
  app.add_option("--visibility-samples", f.visibility_samples, "rays per light and pixel for ray_traced");
  app.add_option("--camera", f.camera, "px,py,pz,tx,ty,tz")->delimiter(',')->expected(6);
  app.add_option("--yfov", f.yfov, "vertical field of view, degrees (needs a camera)");
  app.add_option("--exposure", f.exposure, "PNG exposure");
  app.add_option("--tonemap", f.tonemap, "PNG tone curve: linear, aces or neutral");
  app.add_option("--bit-depth", f.bit_depth, "PNG bits: 8 or 16");
  app.add_flag("--half", f.half, "EXR in half floats");
  app.add_option("--device", f.device, "Vulkan device name substring (else PEM_DEVICE)");
  app.add_option("-o,--output", f.outputs, "OUT.png or OUT.exr, once or more")->required();
  app.footer(kRenderFooter);
}

// Flags are folded into the request JSON, so one parser checks them and the file alike.
Expected<nlohmann::json> request_json(const Flags& f) {
  nlohmann::json flags = nlohmann::json::object();
  if (f.scene) flags["scene"] = *f.scene;
  if (f.probe) flags["probe"] = *f.probe;
  if (f.quality) flags["quality"] = *f.quality;
  if (f.visibility) flags["visibility"] = *f.visibility;
  if (f.tonemap) flags["output"]["tonemap"] = *f.tonemap;
  if (f.half) flags["output"]["half"] = true;
  if (!f.size.empty()) {
    flags["width"] = f.size[0];
    flags["height"] = f.size[1];
  }
  if (!f.camera.empty()) {
    flags["camera"]["position"] = {f.camera[0], f.camera[1], f.camera[2]};
    flags["camera"]["target"] = {f.camera[3], f.camera[4], f.camera[5]};
  }
  if (f.yfov) flags["camera"]["yfov_deg"] = *f.yfov;
  if (f.exposure) flags["output"]["exposure"] = *f.exposure;
  if (f.lights) flags["lights"] = *f.lights;
  if (f.samples) flags["samples"] = *f.samples;
  if (f.seed) flags["seed"] = *f.seed;
  if (f.visibility_samples) flags["visibility_samples"] = *f.visibility_samples;
  if (f.rotation) flags["probe_rotation_deg"] = *f.rotation;
  if (f.bit_depth) flags["output"]["bit_depth"] = int(*f.bit_depth);

  nlohmann::json request = nlohmann::json::object();
  if (!f.request_path.empty()) {
    PEM_TRY(file, read_request_file(f.request_path));
    request = file;
  }
  if (!request.is_object()) return make_error(ErrorCode::InvalidArgument, "the request must be a JSON object");
  if (flags.contains("camera") && !flags["camera"].contains("position") && !request.contains("camera"))
    return make_error(ErrorCode::InvalidArgument, "--yfov needs a camera: give --camera or a request with one");
  request.merge_patch(flags);
  return request;
}

void print_validation(const std::vector<gpu::ValidationMessage>& messages) {
  for (const auto& m : messages)
    std::fprintf(stderr, "pemrender: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
}

}  // namespace

int render_command(const Args& args) {
  CLI::App app{"Render a request to PNG and/or EXR.", "pemrender render"};
  Flags flags;
  add_flags(app, flags);
  if (auto done = parse_command_line(app, args)) return *done;
  auto json = request_json(flags);
  if (!json.ok()) return fail(json.error());
  auto request = api::parse_render_request(*json);
  if (!request.ok()) return fail(request.error());
  const auto resolved = api::resolve_paths(*request, std::filesystem::current_path());

  auto ctx = api::open_device({flags.device, stderr_log()});
  if (!ctx.ok()) return fail(ctx.error());
  std::fprintf(stderr, "pemrender: device %s (%s)\n", (*ctx)->info().name.c_str(), (*ctx)->info().type.c_str());

  auto result = api::render(**ctx, resolved);
  if (!result.ok()) return fail(result.error());
  for (const auto& note : result->notes) std::fprintf(stderr, "pemrender: %s\n", note.c_str());
  std::string times;
  for (const auto& s : result->stages) times += (times.empty() ? "" : ", ") + s.stage + " " + seconds_text(s.seconds);
  if (!times.empty()) std::fprintf(stderr, "pemrender: time: %s\n", times.c_str());

  for (const std::filesystem::path path : flags.outputs) {
    auto format = format_of(path);
    if (!format.ok()) return fail(format.error());
    api::OutputOptions output = resolved.output;
    output.format = *format;
    auto bytes = api::encode_output(result->frame, output, resolved.background);
    if (!bytes.ok()) return fail(bytes.error());
    if (auto written = write_bytes(path, *bytes); !written.ok()) return fail(written.error());
    std::fprintf(stderr, "pemrender: wrote %s\n", path.string().c_str());
  }
  print_validation(result->validation);
  print_validation((*ctx)->take_validation_messages());
  return 0;
}

int devices_command(const Args& args) {
  CLI::App app{"Show the Vulkan device that would be chosen (PEM_DEVICE, PEM_VALIDATION).", "pemrender devices"};
  std::string device;
  app.add_option("--device", device, "Vulkan device name substring (else PEM_DEVICE)");
  if (auto done = parse_command_line(app, args)) return *done;
  auto ctx = api::open_device({device, stderr_log()});
  if (!ctx.ok()) return fail(ctx.error());
  const auto& info = (*ctx)->info();
  std::printf("chosen: %s (%s), Vulkan %u.%u, driver %s\n", info.name.c_str(), info.type.c_str(),
              VK_API_VERSION_MAJOR(info.api_version), VK_API_VERSION_MINOR(info.api_version), info.driver.c_str());
  return 0;
}

}  // namespace pem::cli
