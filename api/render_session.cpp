#include "render_session.hpp"

namespace pem::api {

Expected<std::unique_ptr<RenderSession>> RenderSession::create(gpu::Context& ctx, const SessionOptions& options) {
  PEM_TRY(lighting, LightingCache::create(options.lighting_bytes, options.disk_cache, options.log));
  return std::unique_ptr<RenderSession>(new RenderSession(ctx, std::move(lighting), options));
}

Expected<const GBufferPass*> RenderSession::gbuffer_pass() {
  std::lock_guard lock(gbuffer_mutex_);
  if (!gbuffer_) {
    PEM_TRY(pass, GBufferPass::create(*ctx_));
    gbuffer_.emplace(std::move(pass));
  }
  return &*gbuffer_;
}

void RenderSession::replace_device(gpu::Context& fresh) {
  scenes_.clear();
  shadows_.clear();
  device_lighting_.clear();
  {
    std::lock_guard lock(gbuffer_mutex_);
    gbuffer_.reset();
  }
  ctx_ = &fresh;
}

}  // namespace pem::api
