#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "gpu/context.hpp"
#include "lighting/probe_lighting.hpp"
#include "image/display_transform.hpp"
#include "image/image_io.hpp"
#include "probe/equirect.hpp"
#include "probe/median_cut.hpp"
#include "probe/probe_energy.hpp"
#include "probe/probe_validation.hpp"

namespace pem::cli {
namespace {

constexpr const char* kProbeHelp =
    "usage: pemrender probe info FILE [--lights N] [--split median|variance] [--sanitize]\n"
    "                            [--json] [--partition OUT.png]\n"
    "Reports resolution, peak and mean luminance, the solid-angle-weighted energy and, with\n"
    "--lights, the median-cut lights. --partition draws the regions and lights on the probe.\n"
    "\n"
    "usage: pemrender probe pem FILE --lights N --light I --level K [--filter fast|exact]\n"
    "                           [--pem-width W] [--device NAME] -o OUT.exr\n"
    "Writes level K of light I's partial environment map (linear radiance, zero outside\n"
    "its footprint) and prints the level's glossiness, footprint and energy.\n";

struct ProbeInfoArgs {
  std::string file;
  uint32_t lights = 0;
  SplitMethod split = SplitMethod::MedianEnergy;
  bool sanitize = false;
  bool json = false;
  std::string partition;
};

Expected<ProbeInfoArgs> parse(const Args& args) {
  ProbeInfoArgs p;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") {
      p.json = true;
    } else if (a == "--sanitize") {
      p.sanitize = true;
    } else if (a == "--lights" || a == "--split" || a == "--partition") {
      if (i + 1 >= args.size()) return make_error(ErrorCode::InvalidArgument, a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--partition") p.partition = v;
      if (a == "--split") {
        if (v != "median" && v != "variance")
          return make_error(ErrorCode::InvalidArgument, "--split must be median or variance, got " + v);
        p.split = v == "median" ? SplitMethod::MedianEnergy : SplitMethod::MinVariance;
      }
      if (a == "--lights") {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        if (*end || n < 1 || n > 65536) return make_error(ErrorCode::InvalidArgument, "--lights must be in [1, 65536]");
        p.lights = uint32_t(n);
      }
    } else if (!a.empty() && a[0] == '-') {
      return make_error(ErrorCode::InvalidArgument, "unknown option " + a);
    } else if (p.file.empty()) {
      p.file = a;
    } else {
      return make_error(ErrorCode::InvalidArgument, "one probe file only");
    }
  }
  if (p.file.empty()) return make_error(ErrorCode::InvalidArgument, "no probe file given");
  if (!p.partition.empty() && p.lights == 0) p.lights = 16;
  return p;
}

void mark(Image& img, int x, int y, glm::vec3 colour) {
  if (x < 0 || y < 0 || x >= int(img.width) || y >= int(img.height)) return;
  float* p = img.at(uint32_t(x), uint32_t(y));
  p[0] = colour.r;
  p[1] = colour.g;
  p[2] = colour.b;
}

// The probe tone-mapped around its mean, region borders in red, light centroids as green crosses.
Image partition_picture(const Image& probe, double mean_luminance, const LightSet& set) {
  DisplayOptions display;
  display.exposure = float(0.5 / std::max(mean_luminance, 1e-30));
  Image img = to_display(probe, display);
  const glm::vec3 red(1, 0, 0), green(0, 1, 0);
  for (const auto& light : set.lights) {
    const auto& r = light.rect;
    for (uint32_t x = r.x0; x < r.x1; ++x) {
      mark(img, int(x), int(r.y0), red);
      mark(img, int(x), int(r.y1) - 1, red);
    }
    for (uint32_t y = r.y0; y < r.y1; ++y) {
      mark(img, int(r.x0), int(y), red);
      mark(img, int(r.x1) - 1, int(y), red);
    }
  }
  for (const auto& light : set.lights) {
    const auto uv = direction_to_uv(light.direction);
    const int cx = int(uv.x * probe.width), cy = int(uv.y * probe.height);
    for (int d = -3; d <= 3; ++d) {
      mark(img, cx + d, cy, green);
      mark(img, cx, cy + d, green);
    }
  }
  return img;
}

nlohmann::json to_json(const glm::dvec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

int probe_info(const Args& args) {
  auto parsed = parse(args);
  if (!parsed.ok()) return fail(parsed.error());
  auto loaded = read_probe(parsed->file);
  if (!loaded.ok()) return fail(loaded.error());
  ProbeValidationOptions options;
  options.sanitize_non_finite = parsed->sanitize;
  auto probe = validate_probe(std::move(loaded->image), options);
  if (!probe.ok()) return fail(probe.error());

  const auto& info = loaded->info;
  const RadiantEnergy energy = probe_energy_cpu(probe->image);
  nlohmann::json out = {{"file", parsed->file},
                        {"width", info.width},
                        {"height", info.height},
                        {"peak", info.peak_luminance},
                        {"mean", info.mean_luminance},
                        {"energy", to_json(energy)},
                        {"notes", info.notes},
                        {"non_finite_replaced", probe->report.non_finite},
                        {"negative_clamped", probe->report.negative_clamped}};
  if (parsed->lights > 0) {
    MedianCutOptions cut{parsed->lights, parsed->split};
    auto set = median_cut(probe->image, cut);
    if (!set.ok()) return fail(set.error());
    nlohmann::json lights = nlohmann::json::array();
    for (const auto& l : set->lights)
      lights.push_back({{"direction", to_json(l.direction)},
                        {"energy", to_json(l.energy)},
                        {"solid_angle", l.solid_angle},
                        {"angular_radius_deg", l.angular_radius * 180.0 / 3.14159265358979323846},
                        {"rect", {l.rect.x0, l.rect.y0, l.rect.x1, l.rect.y1}}});
    out["lights"] = lights;
    out["lights_requested"] = set->requested;
    if (!set->note.empty()) out["lights_note"] = set->note;
    if (!parsed->partition.empty()) {
      EncodeOptions png;
      png.format = ImageFormat::Png;
      const Status written = write_image(parsed->partition, partition_picture(probe->image, info.mean_luminance, *set), png);
      if (!written.ok()) return fail(written.error());
    }
  }

  if (parsed->json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%s: %ux%u, peak %.6g, mean %.6g, energy [%.6g %.6g %.6g]\n", parsed->file.c_str(), info.width,
              info.height, info.peak_luminance, info.mean_luminance, energy.x, energy.y, energy.z);
  for (const auto& note : info.notes) std::printf("  note: %s\n", note.c_str());
  if (out.contains("lights")) {
    std::printf("  %zu lights (asked %u)%s\n", out["lights"].size(), parsed->lights,
                out.contains("lights_note") ? (": " + out["lights_note"].get<std::string>()).c_str() : "");
    for (const auto& l : out["lights"])
      std::printf("  dir [% .4f % .4f % .4f]  energy [%.4g %.4g %.4g]  solid angle %.4g sr  radius %.2f deg\n",
                  l["direction"][0].get<double>(), l["direction"][1].get<double>(), l["direction"][2].get<double>(),
                  l["energy"][0].get<double>(), l["energy"][1].get<double>(), l["energy"][2].get<double>(),
                  l["solid_angle"].get<double>(), l["angular_radius_deg"].get<double>());
  }
  return 0;
}

struct ProbePemArgs {
  std::string file, output, device;
  uint32_t lights = 0, light = 0, level = 0;
  bool have_light = false, have_level = false;
  PemBuildParams pem;
};

Expected<uint32_t> count_arg(const std::string& flag, const std::string& v, long min, long max) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < min || n > max)
    return make_error(ErrorCode::InvalidArgument,
                      flag + " must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return uint32_t(n);
}

Expected<ProbePemArgs> parse_pem(const Args& args) {
  ProbePemArgs p;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (!a.empty() && a[0] == '-') {
      if (i + 1 >= args.size()) return make_error(ErrorCode::InvalidArgument, a + " needs a value");
      const std::string& v = args[++i];
      if (a == "-o") {
        p.output = v;
      } else if (a == "--device") {
        p.device = v;
      } else if (a == "--filter") {
        if (v != "fast" && v != "exact") return make_error(ErrorCode::InvalidArgument, "--filter must be fast or exact");
        p.pem.filter = v == "fast" ? PemFilter::Fast : PemFilter::Exact;
      } else if (a == "--lights") {
        PEM_TRY(n, count_arg(a, v, 1, 65536));
        p.lights = n;
      } else if (a == "--light") {
        PEM_TRY(n, count_arg(a, v, 0, 65535));
        p.light = n;
        p.have_light = true;
      } else if (a == "--level") {
        PEM_TRY(n, count_arg(a, v, 0, 63));
        p.level = n;
        p.have_level = true;
      } else if (a == "--pem-width") {
        PEM_TRY(n, count_arg(a, v, 8, 8192));
        p.pem.base_width = n;
      } else {
        return make_error(ErrorCode::InvalidArgument, "unknown option " + a);
      }
    } else if (p.file.empty()) {
      p.file = a;
    } else {
      return make_error(ErrorCode::InvalidArgument, "one probe file only");
    }
  }
  if (p.file.empty() || p.output.empty() || p.lights == 0 || !p.have_light || !p.have_level)
    return make_error(ErrorCode::InvalidArgument, "probe pem needs FILE, --lights, --light, --level and -o");
  if (p.light >= p.lights)
    return make_error(ErrorCode::InvalidArgument, "--light must be below --lights (" + std::to_string(p.lights) + ")");
  return p;
}

int probe_pem(const Args& args) {
  auto parsed = parse_pem(args);
  if (!parsed.ok()) return fail(parsed.error());
  auto loaded = read_probe(parsed->file);
  if (!loaded.ok()) return fail(loaded.error());
  auto probe = validate_probe(std::move(loaded->image), {});
  if (!probe.ok()) return fail(probe.error());

  auto options = gpu::context_options_from_environment();
  if (!parsed->device.empty()) options.device_filter = parsed->device;
  auto ctx = gpu::Context::create(options);
  if (!ctx.ok()) return fail(ctx.error());
  auto lighting = build_probe_lighting(**ctx, probe->image, {parsed->lights, SplitMethod::MedianEnergy, parsed->pem});
  if (!lighting.ok()) return fail(lighting.error());
  if (parsed->light >= lighting->pems.stacks.size())
    return fail(make_error(ErrorCode::InvalidArgument, "the probe gave only " +
                                                           std::to_string(lighting->pems.stacks.size()) + " lights"));
  const PemStack& stack = lighting->pems.stacks[parsed->light];
  if (parsed->level >= stack.levels.size())
    return fail(make_error(ErrorCode::InvalidArgument,
                           "--level must be below " + std::to_string(stack.levels.size()) + " (levels in the stack)"));
  const PemLevel& level = stack.levels[parsed->level];
  EncodeOptions exr;
  exr.format = ImageFormat::Exr;
  const Status written = write_image(parsed->output, pem_level_image(level), exr);
  if (!written.ok()) return fail(written.error());
  const RadiantEnergy e = pem_level_energy(level);
  std::printf("light %u level %u: %ux%u, g = %.6g, footprint [%u %u %u %u], energy [%.6g %.6g %.6g], %zu bytes\n",
              parsed->light, parsed->level, level.width, level.height, level.glossiness, level.footprint.x0,
              level.footprint.y0, level.footprint.x1, level.footprint.y1, e.x, e.y, e.z, level.bytes());
  std::printf("stack: %zu levels, %zu bytes; all %zu stacks: %zu bytes\n", stack.levels.size(), stack.bytes(),
              lighting->pems.stacks.size(), lighting->pems.bytes());
  return 0;
}

}  // namespace

int probe_command(const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(kProbeHelp, args.empty() ? stderr : stdout);
    return args.empty() ? 64 : 0;
  }
  const Args rest(args.begin() + 1, args.end());
  if (args[0] == "info") return probe_info(rest);
  if (args[0] == "pem") return probe_pem(rest);
  std::fprintf(stderr, "pemrender: unknown probe command '%s'\n%s", args[0].c_str(), kProbeHelp);
  return 64;
}

}  // namespace pem::cli
