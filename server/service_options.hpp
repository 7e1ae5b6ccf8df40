#pragma once
// Everything an operator sets: where the service listens, what it accepts, how much work
// it takes on and how much memory its caches may hold. Every limit has a safe default and
// can be set by a flag or a PEMRENDER_* environment variable (serve --help lists them).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace pem::server {

struct ServiceLimits {
  size_t body_bytes = size_t(256) << 20;     // any request body
  uint64_t probe_pixels = 8192ull * 4096;    // an uploaded probe's texels
  uint64_t scene_triangles = 5'000'000;
  uint64_t texture_pixels = 64ull << 20;     // all of a scene's decoded textures together
  uint64_t output_pixels = 4096ull * 4096;   // width × height of a render
  uint32_t lights = 256;
  uint32_t shadow_map_size = 2048;
  uint32_t reference_samples = 1024;
  // Predicted work of one render, refused before it starts when above this: output pixels ×
  // lights (shading) + lights × map texels (shadow maps) + output pixels × samples (tracer).
  uint64_t work_units = 4096ull * 4096 * 256;
};

struct CacheBudgets {
  size_t probe_bytes = size_t(512) << 20;     // decoded probes
  size_t lighting_bytes = size_t(1) << 30;    // lights and PEM stacks
  size_t scene_bytes = size_t(1) << 30;       // scenes on the device
  size_t shadow_bytes = size_t(1) << 30;      // shadow maps
  size_t result_bytes = size_t(256) << 20;    // encoded images of recent renders
};

struct ServiceOptions {
  std::string host = "127.0.0.1";
  int port = 8080;
  ServiceLimits limits;
  CacheBudgets budgets;
  size_t queue_length = 16;     // renders waiting to start; one more gets 429
  // Two overlap one render's CPU-side steps (readback, encode) with another's device work:
  // +10 % renders per second over one on lavapipe (docs/performance.md, "The service under load").
  size_t concurrent_renders = 2;
  std::chrono::milliseconds deadline{60000};  // a render not started by then gets 503
  size_t http_threads = 32;
  // The lighting cache's disk tier; uploaded probes and scenes are kept beside it, so a
  // restarted service knows them. Without it they live in a temporary folder.
  std::optional<std::filesystem::path> cache_dir;
  std::optional<std::filesystem::path> token_file;
  std::string device_filter;
};

}  // namespace pem::server
