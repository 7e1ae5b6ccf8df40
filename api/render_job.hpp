#pragma once
// One render request carried out: probe loaded, frame rendered, images encoded. The
// command line and the service are thin shells over these calls.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/expected.hpp"
#include "gpu/context.hpp"
#include "gpu/validation_scope.hpp"
#include "image/image.hpp"
#include "render_request.hpp"

namespace pem::api {

// Wall time of one stage of a render, in the order the stages ran.
struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct RenderResult {
  Image frame;                     // RGBA linear radiance, alpha = coverage
  std::vector<std::string> notes;  // what was done to the inputs, for the log
  std::vector<StageTime> stages;   // where the time went
  std::optional<double> noise_rel_rms;  // quality "reference": the frame's estimated relative RMS noise
  // Whether the PEM stacks came from the lighting cache (memory or disk) rather than being
  // built for this frame; absent when the frame needed none.
  std::optional<bool> pem_cache_hit;
  // What the validation layer (PEM_VALIDATION=1) said about this request's Vulkan calls,
  // whatever other requests ran on the context at the same time.
  std::vector<gpu::ValidationMessage> validation;
};

class RenderSession;
struct LoadedProbe;

// Paths in `request` must already be resolved (resolve_paths). With a session, probes'
// lights and stacks, scenes and shadow maps are kept for later requests
// (render_session.hpp); without one, each call builds them afresh. Both qualities, the
// PEM render and the reference tracer, go through the session's probe and scene caches.
Expected<RenderResult> render(RenderSession& session, const RenderRequest& request);
// With a probe the caller holds (session_probes.hpp: one sent as bytes) instead of
// request.probe.
Expected<RenderResult> render(RenderSession& session, const RenderRequest& request, const LoadedProbe& probe);
Expected<RenderResult> render(gpu::Context& ctx, const RenderRequest& request);

// EXR: the linear frame unchanged, alpha = coverage. PNG: exposure, tone curve and sRGB,
// 8 or 16 bits; alpha only where the background is transparent, since a viewer would
// otherwise hide every background pixel. `text` is stored in the file (EncodeOptions::text).
Expected<std::vector<uint8_t>> encode_output(const Image& frame, const OutputOptions& output, Background background,
                                             std::vector<std::pair<std::string, std::string>> text = {});

}  // namespace pem::api
