#include "render_session.hpp"

namespace pem::api {

Expected<std::unique_ptr<RenderSession>> RenderSession::create(gpu::Context& ctx, const SessionOptions& options) {
  PEM_TRY(lighting, LightingCache::create(options.lighting_bytes, options.disk_cache));
  return std::unique_ptr<RenderSession>(new RenderSession(ctx, std::move(lighting), options));
}

}  // namespace pem::api
