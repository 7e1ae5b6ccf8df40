#include <cstdio>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "device.hpp"
#include "pem/pem_stack.hpp"
#include "probe_query.hpp"
#include "render_session.hpp"
#include "session_probes.hpp"
#include "shell.hpp"

namespace pem::cli {
namespace {

struct InfoFlags {
  std::string file;
  uint32_t lights = 0;
  SplitMethod split = SplitMethod::MedianEnergy;
  bool sanitize = false;
  bool json = false;
  std::string partition;
};

struct PemFlags {
  std::string file, output, device;
  api::PemLevelQuery query;
};

void add_info(CLI::App& info, InfoFlags& f) {
  info.add_option("FILE", f.file, ".hdr or .exr probe")->required();
  info.add_option("--lights", f.lights, "median-cut lights to report")->check(CLI::Range(1, 65536));
  const std::map<std::string, SplitMethod> splits{{"median", SplitMethod::MedianEnergy},
                                                  {"variance", SplitMethod::MinVariance}};
  info.add_option("--split", f.split, "median or variance")->transform(CLI::CheckedTransformer(splits));
  info.add_flag("--sanitize", f.sanitize, "replace NaN/Inf texels by 0 instead of refusing the probe");
  info.add_flag("--json", f.json, "print the report as JSON");
  info.add_option("--partition", f.partition, "draw the regions and lights on the probe (PNG; 16 lights by default)");
  info.footer("Reports resolution, peak and mean luminance, the solid-angle-weighted energy and, with\n"
              "--lights, the median-cut lights.");
}

void add_pem(CLI::App& pem, PemFlags& f) {
  pem.add_option("FILE", f.file, ".hdr or .exr probe")->required();
  pem.add_option("--lights", f.query.lights, "median-cut lights")->required()->check(CLI::Range(1, 65536));
  pem.add_option("--light", f.query.light, "which light's stack")->required()->check(CLI::Range(0, 65535));
  pem.add_option("--level", f.query.level, "which level of it")->required()->check(CLI::Range(0, 63));
  const std::map<std::string, PemFilter> filters{{"fast", PemFilter::Fast}, {"exact", PemFilter::Exact}};
  pem.add_option("--filter", f.query.pem.filter, "fast or exact")->transform(CLI::CheckedTransformer(filters));
  pem.add_option("--pem-width", f.query.pem.base_width, "width of level 0")->check(CLI::Range(8, 8192));
  pem.add_option("--device", f.device, "Vulkan device name substring (else PEM_DEVICE)");
  pem.add_option("-o", f.output, "OUT.exr")->required();
  pem.footer("Writes level K of light I's partial environment map (linear radiance, zero outside\n"
             "its footprint) and prints the level's glossiness, footprint and energy.");
}

void print_summary(const nlohmann::json& out, const std::string& file, uint32_t asked) {
  std::printf("%s: %ux%u, peak %.6g, mean %.6g, energy [%.6g %.6g %.6g]\n", file.c_str(), out["width"].get<uint32_t>(),
              out["height"].get<uint32_t>(), out["peak"].get<double>(), out["mean"].get<double>(),
              out["energy"][0].get<double>(), out["energy"][1].get<double>(), out["energy"][2].get<double>());
  for (const auto& note : out["notes"]) std::printf("  note: %s\n", note.get<std::string>().c_str());
  if (!out.contains("lights")) return;
  std::printf("  %zu lights (asked %u)%s\n", out["lights"].size(), asked,
              out.contains("lights_note") ? (": " + out["lights_note"].get<std::string>()).c_str() : "");
  for (const auto& l : out["lights"])
    std::printf("  dir [% .4f % .4f % .4f]  energy [%.4g %.4g %.4g]  solid angle %.4g sr  radius %.2f deg\n",
                l["direction"][0].get<double>(), l["direction"][1].get<double>(), l["direction"][2].get<double>(),
                l["energy"][0].get<double>(), l["energy"][1].get<double>(), l["energy"][2].get<double>(),
                l["solid_angle"].get<double>(), l["angular_radius_deg"].get<double>());
}

int probe_info(const InfoFlags& f) {
  const uint32_t lights = f.lights == 0 && !f.partition.empty() ? 16 : f.lights;
  auto probe = api::read_loaded_probe(f.file, f.sanitize);
  if (!probe.ok()) return fail(probe.error());
  auto summary = api::probe_summary(*probe, {lights, f.split});
  if (!summary.ok()) return fail(summary.error());
  if (!f.partition.empty()) {
    auto png = api::partition_png(*probe, *summary->lights);
    if (!png.ok()) return fail(png.error());
    if (auto written = write_bytes(f.partition, *png); !written.ok()) return fail(written.error());
  }
  const nlohmann::json out = api::probe_summary_json(*summary, f.file);
  if (f.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  print_summary(out, f.file, lights);
  return 0;
}

int probe_pem(const PemFlags& f) {
  if (f.query.light >= f.query.lights)
    return fail(make_error(ErrorCode::InvalidArgument,
                           "--light must be below --lights (" + std::to_string(f.query.lights) + ")"));
  auto probe = api::read_loaded_probe(f.file);
  if (!probe.ok()) return fail(probe.error());
  auto ctx = api::open_device({f.device, stderr_log()});
  if (!ctx.ok()) return fail(ctx.error());
  auto session = api::RenderSession::create(**ctx);
  if (!session.ok()) return fail(session.error());
  auto view = api::pem_level(**session, *probe, f.query);
  if (!view.ok()) return fail(view.error());
  EncodeOptions exr;
  exr.format = ImageFormat::Exr;
  if (auto written = write_image(f.output, view->image, exr); !written.ok()) return fail(written.error());
  const PemLevel& level = *view->level;
  const RadiantEnergy e = pem_level_energy(level);
  std::printf("light %u level %u: %ux%u, g = %.6g, footprint [%u %u %u %u], energy [%.6g %.6g %.6g], %zu bytes\n",
              f.query.light, f.query.level, level.width, level.height, level.glossiness, level.footprint.x0,
              level.footprint.y0, level.footprint.x1, level.footprint.y1, e.x, e.y, e.z, level.bytes());
  std::printf("stack: %zu levels, %zu bytes; all %zu stacks: %zu bytes\n", view->stack->levels.size(),
              view->stack->bytes(), view->lighting->pems.stacks.size(), view->lighting->pems.bytes());
  return 0;
}

}  // namespace

int probe_command(const Args& args) {
  CLI::App app{"Inspect a probe: statistics, median-cut lights and PEM levels.", "pemrender probe"};
  app.require_subcommand(1);
  InfoFlags info_flags;
  PemFlags pem_flags;
  CLI::App* info = app.add_subcommand("info", "statistics and median-cut lights");
  CLI::App* pem = app.add_subcommand("pem", "one level of one light's partial environment map");
  add_info(*info, info_flags);
  add_pem(*pem, pem_flags);
  if (auto done = parse_command_line(app, args)) return *done;
  return info->parsed() ? probe_info(info_flags) : probe_pem(pem_flags);
}

}  // namespace pem::cli
