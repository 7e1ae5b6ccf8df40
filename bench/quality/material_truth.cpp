#include "material_truth.hpp"

#include <chrono>

#include "image/image_io.hpp"
#include "reference_job.hpp"
#include "render_request.hpp"

namespace pem::bench {

Status use_own_materials(Case& c, uint32_t samples, const std::filesystem::path& out) {
  c.request.erase("material_override");
  nlohmann::json truth = c.request;
  for (const char* k : {"lights", "shadow_map_size", "pem_filter", "visibility", "visibility_samples"}) truth.erase(k);
  truth["quality"] = "reference";
  truth["samples"] = samples;
  truth["seed"] = kTruthSeed;
  truth["reference_model"] = "gltf";
  auto request = api::parse_render_request(truth);
  if (!request.ok()) return make_error(request.error().code, "case " + c.name + ": " + request.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  auto traced = api::render_reference_job(api::resolve_paths(*request, c.base));
  if (!traced.ok()) return make_error(traced.error().code, "case " + c.name + ": truth: " + traced.error().message);
  TracedTruth t;
  t.samples = samples;
  t.seed = kTruthSeed;
  t.noise_rel_rms = traced->noise_rel_rms.value_or(NAN);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.truth = t;
  c.reference = std::move(traced->frame);
  c.reference_path = out / "truth" / (c.name + ".exr");
  c.lambert = false;
  std::error_code ec;
  std::filesystem::create_directories(c.reference_path.parent_path(), ec);
  if (ec) return make_error(ErrorCode::Io, "cannot create " + c.reference_path.parent_path().string() + ": " + ec.message());
  return write_image(c.reference_path, c.reference, {});
}

}  // namespace pem::bench
