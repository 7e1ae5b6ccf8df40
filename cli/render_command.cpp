#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "image/image_io.hpp"
#include "render_job.hpp"
#include "render_request.hpp"

namespace pem::cli {
namespace {

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", seconds);
  return text;
}

constexpr const char* kRenderHelp =
    "usage: pemrender render [--request R.json] [--scene F] [--probe F] [--rotation DEG]\n"
    "                        [--size WxH] [--quality Q] [--lights N] [--samples N]\n"
    "                        [--visibility shadow_maps|ray_traced] [--visibility-samples N]\n"
    "                        [--camera px,py,pz,tx,ty,tz] [--yfov D]\n"
    "                        [--exposure E] [--tonemap linear|aces|neutral]\n"
    "                        [--bit-depth 8|16] [--half] [--device NAME]\n"
    "                        -o OUT.png|OUT.exr [-o ...]\n"
    "Flags override the request file. With neither scene nor probe it renders the\n"
    "built-in defaults. The output format follows each file's extension. --samples sets\n"
    "the samples per pixel of --quality reference (the CPU path tracer; default 256).\n"
    "--visibility ray_traced replaces the shadow maps by rays traced into each light's\n"
    "region, --visibility-samples per light and pixel (default 64).\n";

Expected<std::vector<double>> numbers(const std::string& text, size_t count, const std::string& flag) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      return make_error(ErrorCode::InvalidArgument, flag + ": '" + item + "' is not a number");
    }
  }
  if (out.size() != count)
    return make_error(ErrorCode::InvalidArgument, flag + " takes " + std::to_string(count) + " comma-separated numbers");
  return out;
}

Expected<nlohmann::json> read_request_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open request file " + path);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    return make_error(ErrorCode::InvalidArgument, path + " is not valid JSON: " + e.what());
  }
}

Expected<ImageFormat> format_of(const std::filesystem::path& path) {
  const auto ext = path.extension().string();
  if (ext == ".png" || ext == ".PNG") return ImageFormat::Png;
  if (ext == ".exr" || ext == ".EXR") return ImageFormat::Exr;
  return make_error(ErrorCode::InvalidArgument, "output " + path.string() + ": extension must be .png or .exr");
}

struct Parsed {
  nlohmann::json request = nlohmann::json::object();
  std::vector<std::filesystem::path> outputs;
  std::string device;
  bool help = false;
};

// Flags are folded into the request JSON, so one parser checks them and the file alike.
Expected<Parsed> parse_args(const Args& args) {
  Parsed p;
  nlohmann::json flags = nlohmann::json::object();
  std::string request_path;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      p.help = true;
      return p;
    }
    if (a == "--half") {
      flags["output"]["half"] = true;
      continue;
    }
    if (i + 1 >= args.size()) return make_error(ErrorCode::InvalidArgument, a + " needs a value (see --help)");
    const std::string& v = args[++i];
    if (a == "-o" || a == "--output") {
      p.outputs.emplace_back(v);
    } else if (a == "--request") {
      request_path = v;
    } else if (a == "--scene") {
      flags["scene"] = v;
    } else if (a == "--probe") {
      flags["probe"] = v;
    } else if (a == "--quality") {
      flags["quality"] = v;
    } else if (a == "--visibility") {
      flags["visibility"] = v;
    } else if (a == "--tonemap") {
      flags["output"]["tonemap"] = v;
    } else if (a == "--device") {
      p.device = v;
    } else if (a == "--size") {
      const auto x = v.find('x');
      PEM_TRY(wh, numbers(x == std::string::npos ? v : v.substr(0, x) + "," + v.substr(x + 1), 2, "--size"));
      flags["width"] = wh[0];
      flags["height"] = wh[1];
    } else if (a == "--camera") {
      PEM_TRY(c, numbers(v, 6, "--camera"));
      flags["camera"]["position"] = {c[0], c[1], c[2]};
      flags["camera"]["target"] = {c[3], c[4], c[5]};
    } else if (a == "--yfov" || a == "--exposure" || a == "--lights" || a == "--rotation" || a == "--bit-depth" ||
               a == "--samples" || a == "--visibility-samples") {
      PEM_TRY(n, numbers(v, 1, a));
      if (a == "--yfov") flags["camera"]["yfov_deg"] = n[0];
      if (a == "--exposure") flags["output"]["exposure"] = n[0];
      if (a == "--lights") flags["lights"] = n[0];
      if (a == "--samples") flags["samples"] = n[0];
      if (a == "--visibility-samples") flags["visibility_samples"] = n[0];
      if (a == "--rotation") flags["probe_rotation_deg"] = n[0];
      if (a == "--bit-depth") flags["output"]["bit_depth"] = int(n[0]);
    } else {
      return make_error(ErrorCode::InvalidArgument, "unknown option " + a + " (see --help)");
    }
  }
  if (!request_path.empty()) {
    PEM_TRY(file, read_request_file(request_path));
    p.request = file;
  }
  if (!p.request.is_object()) return make_error(ErrorCode::InvalidArgument, "the request must be a JSON object");
  if (flags.contains("camera") && !flags["camera"].contains("position") && !p.request.contains("camera"))
    return make_error(ErrorCode::InvalidArgument, "--yfov needs a camera: give --camera or a request with one");
  p.request.merge_patch(flags);
  if (p.outputs.empty()) return make_error(ErrorCode::InvalidArgument, "no output: give -o OUT.png or -o OUT.exr");
  return p;
}

}  // namespace

int render_command(const Args& args) {
  auto parsed = parse_args(args);
  if (!parsed.ok()) return fail(parsed.error());
  if (parsed->help) {
    std::fputs(kRenderHelp, stdout);
    return 0;
  }
  auto request = api::parse_render_request(parsed->request);
  if (!request.ok()) return fail(request.error());
  const auto resolved = api::resolve_paths(*request, std::filesystem::current_path());

  auto options = gpu::context_options_from_environment();
  if (!parsed->device.empty()) options.device_filter = parsed->device;
  auto ctx = gpu::Context::create(options);
  if (!ctx.ok()) return fail(ctx.error());
  std::fprintf(stderr, "pemrender: device %s (%s)\n", (*ctx)->info().name.c_str(), (*ctx)->info().type.c_str());

  auto result = api::render(**ctx, resolved);
  if (!result.ok()) return fail(result.error());
  for (const auto& note : result->notes) std::fprintf(stderr, "pemrender: %s\n", note.c_str());
  std::string times;
  for (const auto& s : result->stages) times += (times.empty() ? "" : ", ") + s.stage + " " + seconds_text(s.seconds);
  if (!times.empty()) std::fprintf(stderr, "pemrender: time: %s\n", times.c_str());

  for (const auto& path : parsed->outputs) {
    auto format = format_of(path);
    if (!format.ok()) return fail(format.error());
    api::OutputOptions output = resolved.output;
    output.format = *format;
    auto bytes = api::encode_output(result->frame, output, resolved.background);
    if (!bytes.ok()) return fail(bytes.error());
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes->data()), std::streamsize(bytes->size()));
    if (!out) return fail(make_error(ErrorCode::Io, "cannot write " + path.string()));
    std::fprintf(stderr, "pemrender: wrote %s\n", path.string().c_str());
  }
  for (const auto& m : (*ctx)->take_validation_messages())
    std::fprintf(stderr, "pemrender: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
  return 0;
}

int devices_command(const Args&) {
  auto ctx = gpu::Context::create(gpu::context_options_from_environment());
  if (!ctx.ok()) return fail(ctx.error());
  const auto& info = (*ctx)->info();
  std::printf("chosen: %s (%s), Vulkan %u.%u, driver %s\n", info.name.c_str(), info.type.c_str(),
              VK_API_VERSION_MAJOR(info.api_version), VK_API_VERSION_MINOR(info.api_version), info.driver.c_str());
  return 0;
}

}  // namespace pem::cli
