// Frame cost through the real render path: a cold first view (probe stacks, scene upload,
// shadow maps, shading) and warm further views of the same scene and probe, which keep
// the stacks, the scene and the shadow maps (api/render_session.hpp). docs/performance.md.
// Not a test: run by hand.
//
//   bench_render [--views N] [--size S] [--quality Q] [--depth-bounds]
// --depth-bounds: shadow maps with depth pyramids, and shading that skips the receivers
// they decide (SessionOptions::depth_bounds).
// Scenes: the built-in default, and the shared helmet (metallic-roughness, textures)
// when ../shared is beside the repository.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "device.hpp"
#include "gpu/context.hpp"
#include "render_job.hpp"
#include "render_request.hpp"
#include "render_session.hpp"

namespace {

void stderr_log(pem::LogLevel, std::string_view text) {
  std::fprintf(stderr, "bench_render: %.*s\n", int(text.size()), text.data());
}


double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Case {
  std::string name, scene, probe;
  pem::Camera camera;
};

// A view turned by `angle` radians about +Y around the camera's target.
pem::Camera orbit(const pem::Camera& c, double angle) {
  const glm::dvec3 d = c.position - c.target;
  const glm::dvec3 turned(std::cos(angle) * d.x + std::sin(angle) * d.z, d.y, -std::sin(angle) * d.x + std::cos(angle) * d.z);
  return {c.target + turned, c.target, c.up, c.yfov_deg};
}

}  // namespace

int main(int argc, char** argv) {
  uint32_t views = 4, size = 512;
  std::string quality = "balanced";
  pem::api::SessionOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--views" && i + 1 < argc) views = uint32_t(std::stoul(argv[++i]));
    else if (a == "--size" && i + 1 < argc) size = uint32_t(std::stoul(argv[++i]));
    else if (a == "--quality" && i + 1 < argc) quality = argv[++i];
    else if (a == "--depth-bounds") options.depth_bounds = true;
    else {
      std::fprintf(stderr, "usage: bench_render [--views N] [--size S] [--quality draft|balanced|high] [--depth-bounds]\n");
      return 2;
    }
  }
  auto ctx = pem::api::open_device({"", stderr_log});
  if (!ctx.ok()) {
    std::fprintf(stderr, "bench_render: %s\n", ctx.error().message.c_str());
    return 1;
  }
  std::vector<Case> cases = {{"default scene, built-in sky", "default", "default", {{3.0, 1.6, 6.0}, {0.0, 0.6, 0.0}, {0, 1, 0}, 40}}};
  const std::filesystem::path shared = std::filesystem::path(PEM_SOURCE_DIR).parent_path() / "shared" / "assets";
  if (std::filesystem::is_directory(shared))
    cases.push_back({"DamagedHelmet, venice.hdr", (shared / "scenes/DamagedHelmet/glTF/DamagedHelmet.gltf").string(),
                     (shared / "probes/venice.hdr").string(), {{2.68, 1.70, 3.64}, {0.0, 0.0, -0.19}, {0, 1, 0}, 40}});
  std::printf("device: %s; %u x %u, quality %s, %u views each%s\n", (*ctx)->info().name.c_str(), size, size,
              quality.c_str(), views, options.depth_bounds ? ", depth bounds" : "");
  std::printf("| scene | cold first view (s) | warm further view (s, mean) | cold / warm |\n|---|---|---|---|\n");
  for (const Case& c : cases) {
    auto session = pem::api::RenderSession::create(**ctx, options);
    if (!session.ok()) return 1;
    auto parsed = pem::api::parse_render_request_text("{\"quality\": \"" + quality + "\"}");
    if (!parsed.ok()) {
      std::fprintf(stderr, "bench_render: %s\n", parsed.error().message.c_str());
      return 2;
    }
    pem::api::RenderRequest request = *parsed;
    request.scene = c.scene;
    request.probe = c.probe;
    request.width = request.height = size;
    double cold = 0.0, warm = 0.0;
    std::vector<pem::api::StageTime> warm_stages;
    for (uint32_t v = 0; v <= views; ++v) {
      request.camera = orbit(c.camera, 0.05 * v);
      const auto t0 = std::chrono::steady_clock::now();
      const auto result = pem::api::render(**session, request);
      const double t = seconds_since(t0);
      if (!result.ok()) {
        std::fprintf(stderr, "bench_render: %s: %s\n", c.name.c_str(), result.error().message.c_str());
        return 1;
      }
      (v == 0 ? cold : warm) += t;
      if (v == 0) continue;
      for (const auto& s : result->stages) {
        auto same = std::find_if(warm_stages.begin(), warm_stages.end(), [&](const auto& w) { return w.stage == s.stage; });
        if (same == warm_stages.end()) warm_stages.push_back({s.stage, s.seconds / views});
        else same->seconds += s.seconds / views;
      }
    }
    warm /= std::max(views, 1u);
    const auto stats = (*session)->stats();
    std::printf("| %s | %.2f | %.2f | %.1f |\n", c.name.c_str(), cold, warm, cold / warm);
    std::printf("    warm stages (s, mean):");
    for (const auto& s : warm_stages) std::printf(" %s %.3f;", s.stage.c_str(), s.seconds);
    std::printf("\n    shadow maps: %llu builds, %llu hits; stacks: %llu builds\n",
                (unsigned long long)stats.shadows.builds, (unsigned long long)stats.shadows.hits,
                (unsigned long long)stats.lighting.builds);
  }
  return 0;
}
