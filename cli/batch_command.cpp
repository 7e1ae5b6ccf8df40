#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "batch_manifest.hpp"
#include "batch_plan.hpp"
#include "batch_progress.hpp"
#include "batch_runner.hpp"
#include "device.hpp"
#include "render_session.hpp"
#include "scene_views.hpp"
#include "shell.hpp"
#include "status_map.hpp"

namespace pem::cli {
namespace {

// On the 2-core development VM two items in flight took a median 0.92 of one's time and
// three no less than two (docs/performance.md, "Batches").
constexpr uint32_t kDefaultJobs = 2;

constexpr const char* kBatchFooter =
    "A manifest is JSON Lines or a JSON array of render requests (pemrender render\n"
    "--request), each with \"output\": a path, or {\"path\": ..., output options}, and\n"
    "optionally \"view\" instead of a camera. Relative paths are the manifest's folder's.\n"
    "--scenes renders every .gltf/.glb directly in DIR from each of --views (front, back,\n"
    "left, right, top, three-quarter) as OUT-DIR/<scene>-<view>.png, framing its bounds.\n"
    "--resume skips outputs that are newer than their scene and probe and were made from\n"
    "the same request (its hash is stored in the image). --shard I/N (I from 1) renders\n"
    "the I-th of N disjoint shares: N machines with one manifest cover it exactly once.\n"
    "Exit status: 0 all done, 1 some items failed (the rest written), 2 bad manifest or\n"
    "usage.";

struct Flags {
  std::string manifest, scenes, out_dir, views = "three-quarter", shard, device;
  std::optional<std::string> probe, quality, format, tonemap, background;
  std::vector<double> size;
  std::optional<double> exposure, rotation, lights;
  uint32_t jobs = kDefaultJobs;
  bool resume = false, json = false;
};

void add_flags(CLI::App& app, Flags& f) {
  auto* manifest = app.add_option("manifest", f.manifest, "JSON Lines or JSON array of render requests");
  auto* scenes = app.add_option("--scenes", f.scenes, "folder of .gltf/.glb scenes (instead of a manifest)");
  manifest->excludes(scenes);
  auto* out_dir = app.add_option("--out-dir", f.out_dir, "where --scenes writes <scene>-<view>.png");
  out_dir->needs(scenes);
  scenes->needs(out_dir);
  for (auto* option :
       {app.add_option("--views", f.views, "with --scenes: comma-separated views (default three-quarter)"),
        app.add_option("--probe", f.probe, "with --scenes: .hdr/.exr probe, or default"),
        app.add_option("--size", f.size, "with --scenes: frame size WxH")->delimiter('x')->expected(2),
        app.add_option("--quality", f.quality, "with --scenes: draft, balanced or high"),
        app.add_option("--lights", f.lights, "with --scenes: lights from the median cut"),
        app.add_option("--rotation", f.rotation, "with --scenes: probe rotation, degrees"),
        app.add_option("--format", f.format, "with --scenes: png or exr"),
        app.add_option("--exposure", f.exposure, "with --scenes: PNG exposure"),
        app.add_option("--tonemap", f.tonemap, "with --scenes: PNG tone curve: linear, aces or neutral"),
        app.add_option("--background", f.background, "with --scenes: probe or transparent")})
    option->needs(scenes);
  app.add_option("--jobs", f.jobs, "items rendered at once on the one device")->check(CLI::PositiveNumber);
  app.add_flag("--resume", f.resume, "skip outputs that are up to date");
  app.add_option("--shard", f.shard, "I/N: render the I-th of N shares (I from 1)");
  app.add_flag("--json", f.json, "progress as JSON lines on stdout");
  app.add_option("--device", f.device, "Vulkan device name substring (else PEM_DEVICE)");
  app.footer(kBatchFooter);
}

// The flags every --scenes item shares, as a request the one parser checks.
nlohmann::json shared_request(const Flags& f) {
  nlohmann::json r = nlohmann::json::object();
  r["output"] = nlohmann::json::object();
  if (f.probe) r["probe"] = *f.probe;
  if (f.quality) r["quality"] = *f.quality;
  if (f.lights) r["lights"] = *f.lights;
  if (f.rotation) r["probe_rotation_deg"] = *f.rotation;
  if (f.background) r["background"] = *f.background;
  if (!f.size.empty()) {
    r["width"] = f.size[0];
    r["height"] = f.size[1];
  }
  if (f.format) r["output"]["format"] = *f.format;
  if (f.exposure) r["output"]["exposure"] = *f.exposure;
  if (f.tonemap) r["output"]["tonemap"] = *f.tonemap;
  return r;
}

Expected<std::vector<api::BatchItem>> batch_items(const Flags& f) {
  if (!f.manifest.empty()) return api::read_batch_manifest(f.manifest);
  if (f.scenes.empty()) return make_error(ErrorCode::InvalidArgument, "give a manifest or --scenes DIR (see --help)");
  PEM_TRY(views, api::parse_named_views(f.views));
  return api::scene_view_items({f.scenes, views, f.out_dir, shared_request(f)});
}

int usage_error(const Error& error) {
  std::fprintf(stderr, "pemrender: %s\n", error.message.c_str());
  return api::batch_usage_exit_code();
}

}  // namespace

int batch_command(const Args& args) {
  CLI::App app{"Render many requests in one process: a manifest, or a folder of scenes from named views.",
               "pemrender batch"};
  Flags flags;
  add_flags(app, flags);
  if (auto done = parse_command_line(app, args)) return *done == 0 ? 0 : api::batch_usage_exit_code();
  auto items = batch_items(flags);
  if (!items.ok()) return usage_error(items.error());
  api::Shard shard;
  if (!flags.shard.empty()) {
    auto parsed = api::parse_shard(flags.shard);
    if (!parsed.ok()) return usage_error(parsed.error());
    shard = *parsed;
  }
  const std::vector<api::BatchItem> planned = api::plan_batch(std::move(*items), shard);

  auto ctx = api::open_device({flags.device, stderr_log()});
  if (!ctx.ok()) return fail(ctx.error());
  api::SessionOptions session_options;
  session_options.every_pem_level = true;
  auto session = api::RenderSession::create(**ctx, session_options);
  if (!session.ok()) return fail(session.error());

  const ProgressStyle style = flags.json                ? ProgressStyle::Json
                              : ::isatty(::fileno(stderr)) ? ProgressStyle::Bar
                                                           : ProgressStyle::Lines;
  if (style != ProgressStyle::Json)
    std::fprintf(stderr, "pemrender: device %s (%s)\n", (*ctx)->info().name.c_str(), (*ctx)->info().type.c_str());
  BatchReporter reporter(style, stderr, stdout);
  reporter.start(planned.size(), flags.jobs);
  const api::BatchCounts counts = api::run_batch(**session, planned, {flags.jobs, flags.resume},
                                                 [&](const api::BatchEvent& e) { reporter.event(e); });
  reporter.summary(counts);
  for (const auto& m : (*ctx)->take_validation_messages())
    std::fprintf(stderr, "pemrender: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
  return api::batch_exit_code(counts);
}

}  // namespace pem::cli
