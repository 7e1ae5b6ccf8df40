// `pemrender bench quality`: error against time and memory for a sweep of PEM settings and
// reference-tracer sample counts on the reference cases, and the PEM renderer's speed-up
// over the tracer at the error of the `balanced` preset, and the front of configurations
// across the Lambert cases the presets are chosen on. Writes quality.json, quality.md and
// quality.png.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "error_curve.hpp"
#include "image/image_io.hpp"
#include "image_metrics.hpp"
#include "pareto_front.hpp"
#include "plot_png.hpp"
#include "process_memory.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"

namespace pem::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kHelp =
    "usage: pemrender bench quality [--cases DIR] [--out DIR] [--quick] [--case NAME ...]\n"
    "                               [--device NAME]\n"
    "Renders every case JSON in DIR (default ../shared/reference/cases; scene and probe\n"
    "relative to the parent of reference/, reference EXR beside the JSON) over a sweep:\n"
    "the PEM renderer at lights 1,4,16,64,128,256 x shadow maps 256..2048 x filter fast,exact,\n"
    "the draft, balanced and high presets, and the reference tracer at 16,64,256,1024 samples (--quick:\n"
    "lights 4,16,64,128, maps 512,1024, fast; samples 16,64,256). Each point: cold time (fresh\n"
    "session), warm time (the same request again on it), peak RSS increase, relative RMSE\n"
    "and mean LDR-FLIP against the reference. Writes OUT/quality.json, quality.md and\n"
    "quality.png (default OUT: bench-quality), with each configuration's worst error and\n"
    "summed time over the Lambert cases and their front. --case keeps only the named cases.\n"
    "--decompose [--samples-visibility M] [--samples-reference S]: instead of the sweep,\n"
    "the error decomposition at the balanced and high presets: (a) the preset, (b) the\n"
    "exact PEM filter, (c) ray-traced visibility (M rays per light and pixel, default 64),\n"
    "(d) both, and (e) the reference tracer (S samples, default 1024). Writes\n"
    "OUT/decomposition.json and decomposition.md.\n";

struct Sweep {
  std::string name;
  std::vector<uint32_t> lights, maps, samples;
  std::vector<PemFilter> filters;
};

Sweep full_sweep() { return {"full", {1, 4, 16, 64, 128, 256}, {256, 512, 1024, 2048}, {16, 64, 256, 1024}, {PemFilter::Fast, PemFilter::Exact}}; }
Sweep quick_sweep() { return {"quick", {4, 16, 64, 128}, {512, 1024}, {16, 64, 256}, {PemFilter::Fast}}; }
// --test-sweep (not in the help): the smallest sweep that exercises every kind of point.
Sweep test_sweep() { return {"test", {2}, {256}, {4, 16}, {PemFilter::Fast}}; }

struct Options {
  fs::path cases = "../shared/reference/cases";
  fs::path out = "bench-quality";
  Sweep sweep = full_sweep();
  std::vector<std::string> only;
  std::string device;
  bool help = false;
  bool decompose = false;
  uint32_t visibility_samples = 64;
  uint32_t reference_samples = 1024;
};

Expected<uint32_t> count_option(const std::string& flag, const std::string& value, uint32_t max) {
  try {
    size_t used = 0;
    const unsigned long n = std::stoul(value, &used);
    if (used == value.size() && n >= 1 && n <= max) return uint32_t(n);
  } catch (const std::exception&) {
  }
  return make_error(ErrorCode::InvalidArgument, flag + " must be an integer in [1, " + std::to_string(max) + "], got '" +
                                                    value + "'");
}

Expected<Options> parse_options(const Args& args) {
  if (args.empty() || args[0] != "quality") {
    Options o;
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
      o.help = true;
      return o;
    }
    return make_error(ErrorCode::InvalidArgument, "bench: the only benchmark is 'quality' (pemrender bench quality --help)");
  }
  Options o;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
      return o;
    }
    if (a == "--quick") {
      o.sweep = quick_sweep();
      continue;
    }
    if (a == "--test-sweep") {
      o.sweep = test_sweep();
      continue;
    }
    if (a == "--decompose") {
      o.decompose = true;
      continue;
    }
    if (a != "--cases" && a != "--out" && a != "-o" && a != "--case" && a != "--device" &&
        a != "--samples-visibility" && a != "--samples-reference")
      return make_error(ErrorCode::InvalidArgument, "unknown option " + a + " (see --help)");
    if (i + 1 >= args.size()) return make_error(ErrorCode::InvalidArgument, a + " needs a value (see --help)");
    const std::string& v = args[++i];
    if (a == "--samples-visibility") {
      PEM_TRY(n, count_option(a, v, 4096));
      o.visibility_samples = n;
    } else if (a == "--samples-reference") {
      PEM_TRY(n, count_option(a, v, 1u << 20));
      o.reference_samples = n;
    } else if (a == "--cases") {
      o.cases = v;
    } else if (a == "--out" || a == "-o") {
      o.out = v;
    } else if (a == "--case") {
      o.only.push_back(v);
    } else {
      o.device = v;
    }
  }
  return o;
}

struct Case {
  std::string name;
  fs::path file;
  fs::path base;  // what scene and probe paths are relative to
  fs::path reference_path;
  json request;   // the case as read
  Image reference;
  api::CompareMask mask = api::CompareMask::Covered;
  bool lambert = false;  // the Lambert override: the cases the error targets speak of
};

Expected<json> read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorCode::NotFound, "cannot open case " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return make_error(ErrorCode::Io, "cannot read case " + path.string());
  try {
    return json::parse(text.str());
  } catch (const json::parse_error& e) {
    return make_error(ErrorCode::InvalidArgument, "case " + path.string() + " is not valid JSON: " + e.what());
  }
}

Expected<Case> load_case(const fs::path& file) {
  Case c;
  c.file = file;
  PEM_TRY(j, read_json(file));
  if (!j.is_object()) return make_error(ErrorCode::InvalidArgument, "case " + file.string() + " is not a JSON object");
  c.name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : file.stem().string();
  auto parsed = api::parse_render_request(j);
  if (!parsed.ok())
    return make_error(parsed.error().code, "case " + file.string() + ": " + parsed.error().message);
  std::string image = c.name + ".exr";
  if (j.contains("reference") && j["reference"].is_object() && j["reference"].contains("image") &&
      j["reference"]["image"].is_string())
    image = j["reference"]["image"].get<std::string>();
  c.reference_path = file.parent_path() / image;
  if (!fs::exists(c.reference_path))
    return make_error(ErrorCode::NotFound, "case " + c.name + ": reference image " + c.reference_path.string() + " not found");
  auto ref = read_image(c.reference_path);
  if (!ref.ok()) return make_error(ref.error().code, "case " + c.name + ": reference " + ref.error().message);
  if (ref->channels < 3)
    return make_error(ErrorCode::InvalidArgument, "case " + c.name + ": reference has fewer than 3 channels");
  if (ref->width != parsed->width || ref->height != parsed->height)
    return make_error(ErrorCode::InvalidArgument,
                      "case " + c.name + ": reference " + c.reference_path.string() + " is " +
                          std::to_string(ref->width) + "x" + std::to_string(ref->height) + " but the case renders " +
                          std::to_string(parsed->width) + "x" + std::to_string(parsed->height));
  c.reference = std::move(*ref);
  c.mask = parsed->background == api::BackgroundMode::Probe ? api::CompareMask::All : api::CompareMask::Covered;
  c.lambert = parsed->material_override == api::MaterialOverride::Lambert;
  // cases/x.json -> reference/ -> the folder that holds assets/
  c.base = fs::absolute(file).parent_path().parent_path().parent_path();
  c.request = std::move(j);
  return c;
}

Expected<std::vector<Case>> load_cases(const Options& o) {
  std::error_code ec;
  if (!fs::is_directory(o.cases, ec))
    return make_error(ErrorCode::NotFound, "cases folder " + o.cases.string() + " does not exist");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(o.cases, ec))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  if (ec) return make_error(ErrorCode::Io, "cannot list " + o.cases.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  std::vector<Case> cases;
  for (const auto& f : files) {
    PEM_TRY(c, load_case(f));
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), c.name) == o.only.end()) continue;
    cases.push_back(std::move(c));
  }
  if (cases.empty())
    return make_error(ErrorCode::NotFound, "no case JSON" + std::string(o.only.empty() ? "" : " of the names given") +
                                               " in " + o.cases.string());
  return cases;
}

struct Point {
  bool reference = false;   // the reference tracer, else the PEM renderer
  std::string preset;       // a preset as it is (draft, balanced, high); empty: the point's own knobs
  uint32_t lights = 0, map = 0, samples = 0;
  PemFilter filter = PemFilter::Fast;
  double cold_s = NAN, warm_s = NAN, error = NAN, coverage_mismatch = NAN, flip = NAN;
  std::optional<double> noise;
  uint64_t peak_bytes = 0;
  std::string failure;
  ErrorCode failure_code = ErrorCode::Internal;
};

const char* filter_name(PemFilter f) { return f == PemFilter::Exact ? "exact" : "fast"; }

json point_request(const Case& c, const Point& p) {
  json j = c.request;
  for (const char* k : {"lights", "shadow_map_size", "pem_filter", "samples"}) j.erase(k);
  if (p.reference) {
    j["quality"] = "reference";
    j["samples"] = p.samples;
  } else {
    j["quality"] = p.preset.empty() ? "balanced" : p.preset;
    if (p.preset.empty()) {
      j["lights"] = p.lights;
      j["shadow_map_size"] = p.map;
      j["pem_filter"] = filter_name(p.filter);
    }
  }
  return j;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Cold: a fresh session (probe decode, PEM build, scene upload, shadow maps, shading).
// Warm: the same request again on that session.
void run_point(gpu::Context& ctx, const Case& c, Point& p) {
  auto request = api::parse_render_request(point_request(c, p));
  if (!request.ok()) {
    p.failure = request.error().message;
    p.failure_code = request.error().code;
    return;
  }
  const auto resolved = api::resolve_paths(*request, c.base);
  const uint64_t lifetime_peak = lifetime_peak_rss();
  const PeakWindow window = open_peak_window();
  auto t0 = std::chrono::steady_clock::now();
  // Room for the largest point's maps (256 lights at 2048^2: 4 GiB), so every warm frame
  // measures a further view that reuses them; the session's default keeps 1 GiB.
  api::SessionOptions session_options;
  session_options.shadow_bytes = size_t(8) << 30;
  auto session = api::RenderSession::create(ctx, session_options);
  if (!session.ok()) {
    p.failure = session.error().message;
    p.failure_code = session.error().code;
    return;
  }
  auto cold = api::render(**session, resolved);
  p.cold_s = seconds_since(t0);
  if (!cold.ok()) {
    p.failure = cold.error().message;
    p.failure_code = cold.error().code;
    return;
  }
  t0 = std::chrono::steady_clock::now();
  auto warm = api::render(**session, resolved);
  p.warm_s = seconds_since(t0);
  p.peak_bytes = peak_increase(window, lifetime_peak);
  if (!warm.ok()) {
    p.failure = warm.error().message;
    p.failure_code = warm.error().code;
    return;
  }
  auto diff = api::compare_images(warm->frame, c.reference, c.mask);
  if (!diff.ok()) {
    p.failure = diff.error().message;
    p.failure_code = diff.error().code;
    return;
  }
  p.error = diff->rel_rmse;
  p.coverage_mismatch = diff->coverage_mismatch;
  p.flip = diff->flip_mean;
  p.noise = warm->noise_rel_rms;
}

std::string describe(const Point& p) {
  char text[96];
  if (p.reference) std::snprintf(text, sizeof text, "reference %u spp", p.samples);
  else if (!p.preset.empty()) std::snprintf(text, sizeof text, "%s preset", p.preset.c_str());
  else std::snprintf(text, sizeof text, "pem %u lights, %u maps, %s", p.lights, p.map, filter_name(p.filter));
  return text;
}

struct CaseSummary {
  double error = NAN, warm_s = NAN, cold_s = NAN;
  std::optional<TimeAtError> tracer;
  double speedup = NAN;  // tracer time / PEM warm time (a bound unless Interpolated)
};

// The tracer's points in order of samples, at their warm times.
std::vector<TimeError> tracer_curve(const std::vector<Point>& points) {
  std::vector<const Point*> ref;
  for (const auto& p : points)
    if (p.reference && p.failure.empty() && std::isfinite(p.error)) ref.push_back(&p);
  std::sort(ref.begin(), ref.end(), [](const Point* a, const Point* b) { return a->samples < b->samples; });
  std::vector<TimeError> curve;
  for (const Point* p : ref) curve.push_back({p->warm_s, p->error});
  return curve;
}

CaseSummary summarise(const std::vector<Point>& points) {
  CaseSummary s;
  for (const auto& p : points)
    if (p.preset == "balanced" && p.failure.empty()) {
      s.error = p.error;
      s.warm_s = p.warm_s;
      s.cold_s = p.cold_s;
    }
  if (!std::isfinite(s.error)) return s;
  s.tracer = time_at_error(tracer_curve(points), s.error);
  if (s.tracer && s.warm_s > 0) s.speedup = s.tracer->time / s.warm_s;
  return s;
}

std::string kind_name(TimeAtError::Kind k) {
  switch (k) {
    case TimeAtError::Kind::Interpolated: return "interpolated";
    case TimeAtError::Kind::AtMost: return "at_most";
    case TimeAtError::Kind::NotReached: return "not_reached";
  }
  return "";
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

json machine_info() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(colon + 2);
      break;
    }
  return {{"host", host}, {"cpu", cpu}, {"cores", std::thread::hardware_concurrency()}};
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json point_json(const Point& p) {
  json j = {{"renderer", p.reference ? "reference" : "pem"}};
  if (!p.preset.empty()) j["preset"] = p.preset;
  if (p.reference) j["samples"] = p.samples;
  if (!p.reference && p.preset.empty()) {
    j["lights"] = p.lights;
    j["shadow_map_size"] = p.map;
    j["pem_filter"] = filter_name(p.filter);
  }
  j["cold_s"] = finite_or_null(p.cold_s);
  j["warm_s"] = finite_or_null(p.warm_s);
  j["peak_rss_increase_mib"] = double(p.peak_bytes) / (1024.0 * 1024.0);
  j["rel_rmse"] = finite_or_null(p.error);
  j["coverage_mismatch"] = finite_or_null(p.coverage_mismatch);
  j["flip"] = finite_or_null(p.flip);
  if (p.noise) j["noise_rel_rms"] = *p.noise;
  if (!p.failure.empty()) j["failed"] = p.failure;
  return j;
}

struct Results {
  json machine, device;
  std::string date, sweep, memory_method;
  std::vector<const Case*> cases;
  std::vector<std::vector<Point>> points;
};

// Geometric mean of the speed-ups where the tracer's curve crosses the preset's error.
std::pair<double, size_t> geomean_speedup(const std::vector<CaseSummary>& summaries) {
  double log_sum = 0;
  size_t n = 0;
  for (const auto& s : summaries)
    if (s.tracer && s.tracer->kind == TimeAtError::Kind::Interpolated && std::isfinite(s.speedup) && s.speedup > 0) {
      log_sum += std::log(s.speedup);
      ++n;
    }
  return {n ? std::exp(log_sum / double(n)) : NAN, n};
}

// One configuration (a preset, or lights x maps x filter) over every Lambert case: a
// renderer serves every scene with one setting, so the presets are chosen on this front
// (the worst case's error against the summed warm time), not on any one case's.
struct Configuration {
  std::string label, preset;
  double worst = 0, log_sum = 0, geomean = 0, warm_s = 0, cold_s = 0;  // of the errors: worst, Σ log, geometric mean
  size_t cases = 0;
  bool on_front = false;
};

std::vector<Configuration> across_lambert_cases(const Results& r) {
  std::vector<Configuration> rows;
  size_t lambert_cases = 0;
  for (size_t i = 0; i < r.points.size(); ++i) {
    if (!r.cases[i]->lambert) continue;
    ++lambert_cases;
    for (const Point& p : r.points[i]) {
      if (p.reference || !p.failure.empty() || !(p.error > 0)) continue;
      const std::string label = !p.preset.empty() ? p.preset + " preset"
                                                  : std::to_string(p.lights) + " lights, " + std::to_string(p.map) +
                                                        "² maps, " + filter_name(p.filter);
      auto row = std::find_if(rows.begin(), rows.end(), [&](const Configuration& c) { return c.label == label; });
      if (row == rows.end()) row = rows.insert(rows.end(), Configuration{label, p.preset});
      row->worst = std::max(row->worst, p.error);
      row->log_sum += std::log(p.error);
      row->warm_s += p.warm_s;
      row->cold_s += p.cold_s;
      ++row->cases;
    }
  }
  std::erase_if(rows, [&](const Configuration& c) { return c.cases != lambert_cases || lambert_cases == 0; });
  for (auto& c : rows) c.geomean = std::exp(c.log_sum / double(c.cases));
  std::sort(rows.begin(), rows.end(), [](const Configuration& a, const Configuration& b) { return a.warm_s < b.warm_s; });
  std::vector<TimeError> front_points;
  for (const auto& c : rows) front_points.push_back({c.warm_s, c.worst});
  for (size_t i : pareto_front(front_points)) rows[i].on_front = true;
  return rows;
}

json results_json(const Results& r) {
  json cases = json::array();
  std::vector<CaseSummary> summaries;
  for (size_t i = 0; i < r.points.size(); ++i) {
    const Case& c = *r.cases[i];
    json points = json::array();
    for (const auto& p : r.points[i]) points.push_back(point_json(p));
    const CaseSummary s = summarise(r.points[i]);
    summaries.push_back(s);
    json summary = {{"balanced_rel_rmse", finite_or_null(s.error)},
                    {"balanced_warm_s", finite_or_null(s.warm_s)},
                    {"balanced_cold_s", finite_or_null(s.cold_s)}};
    if (s.tracer) {
      summary["tracer_time_s"] = s.tracer->time;
      summary["tracer_time_kind"] = kind_name(s.tracer->kind);
      summary["speedup"] = finite_or_null(s.speedup);
    }
    cases.push_back({{"name", c.name},
                     {"file", c.file.string()},
                     {"reference", c.reference_path.string()},
                     {"width", c.reference.width},
                     {"height", c.reference.height},
                     {"error_pixels", c.mask == api::CompareMask::All ? "all" : "covered (reference alpha > 0.99)"},
                     {"points", points},
                     {"summary", summary}});
  }
  const auto [geomean, n] = geomean_speedup(summaries);
  json across = json::array();
  for (const auto& c : across_lambert_cases(r)) {
    json row = {{"configuration", c.label},
                {"worst_rel_rmse", c.worst},
                {"geomean_rel_rmse", c.geomean},
                {"warm_s_sum", c.warm_s},
                {"cold_s_sum", c.cold_s},
                {"on_front", c.on_front}};
    if (!c.preset.empty()) row["preset"] = c.preset;
    across.push_back(row);
  }
  return {{"date", r.date},
          {"machine", r.machine},
          {"device", r.device},
          {"sweep", r.sweep},
          {"times", "seconds of wall time; cold = fresh RenderSession + first render, warm = the same request again "
                    "on that session; speed-ups compare PEM warm with reference-tracer warm"},
          {"memory", r.memory_method},
          {"cases", cases},
          {"across_lambert_cases", across},
          {"summary", {{"speedup_geomean", finite_or_null(geomean)}, {"speedup_cases", n}}}};
}

std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

std::string results_markdown(const Results& r) {
  std::ostringstream md;
  md << "# pemrender bench quality (" << r.sweep << " sweep)\n\n"
     << "Date " << r.date << "; machine " << r.machine["host"].get<std::string>() << " ("
     << r.machine["cpu"].get<std::string>() << ", " << r.machine["cores"].get<unsigned>() << " cores); device "
     << r.device["name"].get<std::string>() << " (" << r.device["type"].get<std::string>() << ").\n\n"
     << "Error: relative RMSE against the case's reference EXR (covered pixels, or all pixels where the "
        "background is the probe). FLIP: mean LDR-FLIP over the same pixels, both images shown with the "
        "neutral tone curve, 67 pixels per degree. Cold: a fresh session and the first render (probe decode, PEM build, shadow "
        "maps, shading); warm: the same request again on that session. Memory: " << r.memory_method << ".\n\n";
  std::vector<CaseSummary> summaries;
  for (size_t i = 0; i < r.points.size(); ++i) {
    md << "## " << r.cases[i]->name << "\n\n"
       << "| renderer | lights | maps | filter | samples | error | FLIP | cold s | warm s | peak MiB |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : r.points[i]) {
      const bool knobs = !p.reference && p.preset.empty();
      md << "| " << (p.reference ? "reference" : knobs ? "PEM" : "PEM " + p.preset + " preset") << " | "
         << (knobs ? std::to_string(p.lights) : "") << " | " << (knobs ? std::to_string(p.map) : "") << " | "
         << (knobs ? filter_name(p.filter) : "") << " | "
         << (p.reference ? std::to_string(p.samples) : "") << " | ";
      if (!p.failure.empty()) {
        md << "failed: " << p.failure << " | | | | |\n";
        continue;
      }
      md << fmt("%.2f %%", 100 * p.error) << " | " << fmt("%.4f", p.flip) << " | " << fmt("%.2f", p.cold_s) << " | "
         << fmt("%.3f", p.warm_s) << " | " << fmt("%.0f", double(p.peak_bytes) / (1024.0 * 1024.0)) << " |\n";
    }
    md << "\n";
    summaries.push_back(summarise(r.points[i]));
  }
  md << "## Summary: the balanced preset against the reference tracer at the same error\n\n"
     << "| case | balanced error | PEM warm s | tracer s at that error | speed-up |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < summaries.size(); ++i) {
    const auto& s = summaries[i];
    md << "| " << r.cases[i]->name << " | " << fmt("%.2f %%", 100 * s.error) << " | " << fmt("%.3f", s.warm_s) << " | ";
    if (!s.tracer) {
      md << "– | – |\n";
      continue;
    }
    switch (s.tracer->kind) {
      case TimeAtError::Kind::Interpolated:
        md << fmt("%.2f", s.tracer->time) << " | " << fmt("%.1f×", s.speedup) << " |\n";
        break;
      case TimeAtError::Kind::AtMost:
        md << "≤ " << fmt("%.2f", s.tracer->time) << " (fewest samples already lower) | ≤ " << fmt("%.1f×", s.speedup)
           << " |\n";
        break;
      case TimeAtError::Kind::NotReached:
        md << "not reached (> " << fmt("%.2f", s.tracer->time) << ") | > " << fmt("%.1f×", s.speedup) << " |\n";
        break;
    }
  }
  const auto [geomean, n] = geomean_speedup(summaries);
  md << "\nGeometric mean of the speed-ups over the " << n << " case(s) where the tracer's error–time curve "
     << "crosses the balanced error (log–log interpolation): " << fmt("%.1f×", geomean) << ".\n";
  const auto across = across_lambert_cases(r);
  if (!across.empty()) {
    md << "\n## Across the Lambert cases: one configuration for every scene\n\n"
       << "Each PEM configuration measured on every Lambert case: its worst and geometric-mean error over them, and "
          "its warm and cold times summed over them. Front (●): no other configuration has both a lower worst error "
          "and a lower summed warm time.\n\n"
       << "| configuration | worst error | geometric mean error | warm s, summed | cold s, summed | front |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& c : across)
      md << "| " << (c.preset.empty() ? c.label : "**" + c.label + "**") << " | " << fmt("%.2f %%", 100 * c.worst)
         << " | " << fmt("%.2f %%", 100 * c.geomean) << " | " << fmt("%.3f", c.warm_s)
         << " | " << fmt("%.2f", c.cold_s) << " | " << (c.on_front ? "●" : "") << " |\n";
  }
  return md.str();
}

Status write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return make_error(ErrorCode::Io, "cannot write " + path.string());
  return ok_status();
}

Status write_results(const Results& r, const fs::path& out) {
  PEM_CHECK(write_text(out / "quality.json", results_json(r).dump(2) + "\n"));
  PEM_CHECK(write_text(out / "quality.md", results_markdown(r)));
  std::vector<PlotPanel> panels;
  for (size_t i = 0; i < r.points.size(); ++i) {
    PlotPanel panel{r.cases[i]->name, {}, {}};
    for (const auto& p : r.points[i])
      if (p.failure.empty()) (p.reference ? panel.reference : panel.pem).push_back({p.warm_s, p.error});
    panels.push_back(std::move(panel));
  }
  EncodeOptions png;
  png.format = ImageFormat::Png;
  return write_image(out / "quality.png", plot_error_time(panels), png);
}

// The error decomposition (docs/quality.md): each approximation swapped for its exact term
// in turn, at one preset. (a) as is, (b) the exact lobe for the fast filter, (c) ray-traced
// per-region visibility for the shadow maps, (d) both; what (d) still misses is the
// per-region separation Σ_i VIS_i · PEM_i, against (e), the tracer's full integral.
struct Variant {
  const char* name;
  bool exact_filter, ray_traced;
};
constexpr std::array<Variant, 4> kVariants{{{"preset", false, false},
                                            {"exact_filter", true, false},
                                            {"ray_traced", false, true},
                                            {"exact_filter_ray_traced", true, true}}};
constexpr std::array<const char*, 2> kPresets{"balanced", "high"};

struct Measured {
  double error = NAN, seconds = NAN;
  double error_vs_tracer = NAN;  // against (e)'s frame: the exact integral under the conventions
  std::optional<double> noise;
  Image frame;
  std::string failure;
  ErrorCode failure_code = ErrorCode::Internal;
};

// One render on a fresh session, so every time includes probe decode and PEM build.
Measured measure(gpu::Context& ctx, const Case& c, const json& j) {
  Measured m;
  const auto fail_with = [&m](const Error& e) {
    m.failure = e.message;
    m.failure_code = e.code;
    return m;
  };
  auto request = api::parse_render_request(j);
  if (!request.ok()) return fail_with(request.error());
  const auto t0 = std::chrono::steady_clock::now();
  auto session = api::RenderSession::create(ctx);
  if (!session.ok()) return fail_with(session.error());
  auto rendered = api::render(**session, api::resolve_paths(*request, c.base));
  m.seconds = seconds_since(t0);
  if (!rendered.ok()) return fail_with(rendered.error());
  auto diff = api::compare_images(rendered->frame, c.reference, c.mask);
  if (!diff.ok()) return fail_with(diff.error());
  m.error = diff->rel_rmse;
  m.noise = rendered->noise_rel_rms;
  m.frame = std::move(rendered->frame);
  return m;
}

json variant_request(const Case& c, const char* preset, const Variant& v, uint32_t visibility_samples) {
  json j = c.request;
  for (const char* k : {"lights", "shadow_map_size", "pem_filter", "samples", "visibility", "visibility_samples"})
    j.erase(k);
  j["quality"] = preset;
  if (v.exact_filter) j["pem_filter"] = "exact";
  if (v.ray_traced) {
    j["visibility"] = "ray_traced";
    j["visibility_samples"] = visibility_samples;
  }
  return j;
}

struct Decomposition {
  const Case* c = nullptr;
  std::array<std::array<Measured, 4>, 2> variants;  // [preset][variant]
  Measured reference;
};

json measured_json(const Measured& m) {
  json j = {{"rel_rmse", finite_or_null(m.error)}, {"seconds", finite_or_null(m.seconds)}};
  if (std::isfinite(m.error_vs_tracer)) j["rel_rmse_vs_tracer"] = m.error_vs_tracer;
  if (m.noise) j["noise_rel_rms"] = *m.noise;
  if (!m.failure.empty()) j["failed"] = m.failure;
  return j;
}

// Shares along the path a → c → d → e, as differences of relRMSE: against the images, the
// shadow maps a − c, the fast filter c − d, the per-region separation d − e; against the
// tracer's frame, the same differences with d itself for the separation.
json shares_json(const std::array<Measured, 4>& m, double e) {
  return {{"vs_images", {{"shadow_maps", finite_or_null(m[0].error - m[2].error)},
                         {"fast_filter", finite_or_null(m[2].error - m[3].error)},
                         {"per_region_separation", finite_or_null(m[3].error - e)},
                         {"tracer", finite_or_null(e)}}},
          {"vs_tracer", {{"shadow_maps", finite_or_null(m[0].error_vs_tracer - m[2].error_vs_tracer)},
                         {"fast_filter", finite_or_null(m[2].error_vs_tracer - m[3].error_vs_tracer)},
                         {"per_region_separation", finite_or_null(m[3].error_vs_tracer)}}}};
}

json decomposition_json(const Results& r, const std::vector<Decomposition>& d, uint32_t visibility_samples,
                        uint32_t reference_samples) {
  json cases = json::array();
  for (const Decomposition& c : d) {
    json presets = json::object();
    for (size_t p = 0; p < kPresets.size(); ++p) {
      json variants = json::object();
      for (size_t v = 0; v < kVariants.size(); ++v) variants[kVariants[v].name] = measured_json(c.variants[p][v]);
      variants["shares"] = shares_json(c.variants[p], c.reference.error);
      presets[kPresets[p]] = variants;
    }
    cases.push_back({{"name", c.c->name}, {"presets", presets}, {"reference_tracer", measured_json(c.reference)}});
  }
  return {{"date", r.date},
          {"machine", r.machine},
          {"device", r.device},
          {"visibility_samples", visibility_samples},
          {"reference_samples", reference_samples},
          {"times", "seconds of wall time of one render on a fresh session (probe decode and PEM build included)"},
          {"shares", "relRMSE differences along a -> c -> d -> e. vs_images: shadow_maps = a - c, fast_filter = c - d, "
                     "per_region_separation = d - e, tracer = e; vs_tracer: the same errors measured against e's "
                     "frame, per_region_separation = d (tracer noise included)"},
          {"cases", cases}};
}

std::string decomposition_markdown(const Results& r, const std::vector<Decomposition>& d, uint32_t visibility_samples,
                                   uint32_t reference_samples) {
  std::ostringstream md;
  md << "# pemrender bench quality --decompose\n\n"
     << "Date " << r.date << "; machine " << r.machine["host"].get<std::string>() << " ("
     << r.machine["cpu"].get<std::string>() << ", " << r.machine["cores"].get<unsigned>() << " cores); device "
     << r.device["name"].get<std::string>() << ". Error: relative RMSE against the case's reference EXR. (a) the "
     << "preset, (b) exact PEM filter, (c) ray-traced visibility (" << visibility_samples
     << " rays per light and pixel), (d) both, (e) the reference tracer (" << reference_samples
     << " samples). Shares: shadow maps a − c, fast filter c − d, per-region separation d − e; the columns "
     << "\"vs tracer\" measure (a), (c), (d) against (e)'s frame instead. Times: one render on a fresh session, "
     << "seconds.\n\n"
     << "| case | preset | (a) | (b) | (c) | (d) | (e) | shadow maps | filter | per-region | vs tracer: (a) | (c) | "
        "(d) | times a/b/c/d/e s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto pct = [](double v) { return fmt("%.2f %%", 100 * v); };
  for (const Decomposition& c : d)
    for (size_t p = 0; p < kPresets.size(); ++p) {
      const auto& m = c.variants[p];
      const double e = c.reference.error;
      md << "| " << c.c->name << " | " << kPresets[p];
      for (const Measured& v : m) md << " | " << (v.failure.empty() ? pct(v.error) : "failed: " + v.failure);
      md << " | " << pct(e) << " | " << pct(m[0].error - m[2].error) << " | " << pct(m[2].error - m[3].error) << " | "
         << pct(m[3].error - e) << " | " << pct(m[0].error_vs_tracer) << " | " << pct(m[2].error_vs_tracer) << " | "
         << pct(m[3].error_vs_tracer) << " | ";
      for (const Measured& v : m) md << fmt("%.1f", v.seconds) << "/";
      md << fmt("%.1f", c.reference.seconds) << " |\n";
    }
  return md.str();
}

int decompose_command(gpu::Context& ctx, const Options& options, const std::vector<Case>& cases,
                      const Results& results) {
  std::vector<Decomposition> rows;
  Error first_failure{};
  bool failed = false;
  const auto report = [&](const Case& c, const std::string& what, const Measured& m) {
    if (m.failure.empty()) {
      std::fprintf(stderr, "pemrender: %s: %s: error %.3f%%, %.2f s\n", c.name.c_str(), what.c_str(), 100 * m.error,
                   m.seconds);
      return;
    }
    std::fprintf(stderr, "pemrender: %s: %s: failed: %s\n", c.name.c_str(), what.c_str(), m.failure.c_str());
    if (!failed) first_failure = make_error(m.failure_code, c.name + ": " + what + ": " + m.failure);
    failed = true;
  };
  for (const Case& c : cases) {
    Decomposition row;
    row.c = &c;
    for (size_t p = 0; p < kPresets.size(); ++p)
      for (size_t v = 0; v < kVariants.size(); ++v) {
        row.variants[p][v] = measure(ctx, c, variant_request(c, kPresets[p], kVariants[v], options.visibility_samples));
        report(c, std::string(kPresets[p]) + " " + kVariants[v].name, row.variants[p][v]);
      }
    json traced = c.request;
    traced.erase("visibility");
    traced.erase("visibility_samples");
    traced["quality"] = "reference";
    traced["samples"] = options.reference_samples;
    row.reference = measure(ctx, c, traced);
    report(c, "reference tracer", row.reference);
    if (row.reference.failure.empty())
      for (auto& preset : row.variants)
        for (Measured& m : preset) {
          if (!m.failure.empty()) continue;
          if (auto diff = api::compare_images(m.frame, row.reference.frame, c.mask); diff.ok())
            m.error_vs_tracer = diff->rel_rmse;
        }
    // Only the errors are kept, not the frames, so a long run stays small.
    for (auto& preset : row.variants)
      for (Measured& m : preset) m.frame = Image{};
    row.reference.frame = Image{};
    rows.push_back(std::move(row));
    // Written after every case, so a long run that is stopped keeps what it measured.
    const Status written = [&]() -> Status {
      PEM_CHECK(write_text(options.out / "decomposition.json",
                           decomposition_json(results, rows, options.visibility_samples, options.reference_samples)
                                   .dump(2) +
                               "\n"));
      return write_text(options.out / "decomposition.md",
                        decomposition_markdown(results, rows, options.visibility_samples, options.reference_samples));
    }();
    if (!written.ok()) return fail(written.error());
  }
  for (const auto& m : ctx.take_validation_messages())
    std::fprintf(stderr, "pemrender: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
  std::fprintf(stderr, "pemrender: wrote %s/decomposition.json, decomposition.md\n", options.out.string().c_str());
  if (failed) {
    first_failure.message = "some renders failed (see decomposition.md); first: " + first_failure.message;
    return fail(first_failure);
  }
  return 0;
}

}  // namespace

int bench_command(const Args& args) {
  auto options = parse_options(args);
  if (!options.ok()) return fail(options.error());
  if (options->help) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  auto cases = load_cases(*options);
  if (!cases.ok()) return fail(cases.error());
  std::error_code ec;
  fs::create_directories(options->out, ec);
  if (ec) return fail(make_error(ErrorCode::Io, "cannot create " + options->out.string() + ": " + ec.message()));

  auto ctx_options = gpu::context_options_from_environment();
  if (!options->device.empty()) ctx_options.device_filter = options->device;
  auto ctx = gpu::Context::create(ctx_options);
  if (!ctx.ok()) return fail(ctx.error());
  const auto& info = (*ctx)->info();
  std::fprintf(stderr, "pemrender: device %s (%s)\n", info.name.c_str(), info.type.c_str());

  Results results;
  results.date = utc_now();
  results.machine = machine_info();
  results.device = {{"name", info.name}, {"type", info.type}};
  results.sweep = options->sweep.name;
  results.memory_method = open_peak_window().reset
                              ? "increase of the process's resident peak (VmHWM, reset through /proc/self/clear_refs) "
                                "over its resident size at the start of the point, cold and warm render together; host "
                                "memory only"
                              : "increase of getrusage's lifetime peak RSS during the point (0 where an earlier point "
                                "peaked higher: a lower bound); host memory only";
  if (options->decompose) return decompose_command(**ctx, *options, *cases, results);
  const Sweep& sweep = options->sweep;
  Error first_failure{};
  bool failed = false;
  for (const Case& c : *cases) {
    std::vector<Point> points;
    for (const char* name : {"draft", "balanced", "high"}) {
      Point preset;
      preset.preset = name;
      points.push_back(preset);
    }
    for (PemFilter f : sweep.filters)
      for (uint32_t map : sweep.maps)
        for (uint32_t lights : sweep.lights) {
          Point p;
          p.lights = lights;
          p.map = map;
          p.filter = f;
          points.push_back(p);
        }
    for (uint32_t s : sweep.samples) {
      Point p;
      p.reference = true;
      p.samples = s;
      points.push_back(p);
    }
    for (auto& p : points) {
      run_point(**ctx, c, p);
      if (p.failure.empty())
        std::fprintf(stderr, "pemrender: %s: %s: error %.3f%%, cold %.2f s, warm %.3f s, peak +%.0f MiB\n",
                     c.name.c_str(), describe(p).c_str(), 100 * p.error, p.cold_s, p.warm_s,
                     double(p.peak_bytes) / (1024.0 * 1024.0));
      else {
        std::fprintf(stderr, "pemrender: %s: %s: failed: %s\n", c.name.c_str(), describe(p).c_str(), p.failure.c_str());
        if (!failed) first_failure = make_error(p.failure_code, c.name + ": " + describe(p) + ": " + p.failure);
        failed = true;
      }
    }
    results.cases.push_back(&c);
    results.points.push_back(std::move(points));
    // Written after every case, so a long sweep that is stopped keeps what it measured.
    if (auto written = write_results(results, options->out); !written.ok()) return fail(written.error());
  }
  for (const auto& m : (*ctx)->take_validation_messages())
    std::fprintf(stderr, "pemrender: Vulkan validation %s: %s\n", m.severity.c_str(), m.text.c_str());
  std::fprintf(stderr, "pemrender: wrote %s/quality.json, quality.md, quality.png\n", options->out.string().c_str());
  if (failed) {
    first_failure.message = "some points failed (see quality.md); first: " + first_failure.message;
    return fail(first_failure);
  }
  return 0;
}

}  // namespace pem::cli
