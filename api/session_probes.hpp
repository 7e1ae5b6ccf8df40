#pragma once
// Probes into a session: a request's probe file (or "default"), or a probe a client sent
// as bytes and that the caller names (the service: by content hash). Either way it is
// decoded and validated once and kept in the session's probe cache.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/expected.hpp"
#include "image/image_io.hpp"
#include "render_session.hpp"

namespace pem::api {

// Validation as for rendering (rotation applies to lookups, never by resampling);
// `sanitize` replaces NaN/Inf values by 0 instead of refusing the probe.
Expected<LoadedProbe> make_loaded_probe(DecodedProbe decoded, bool sanitize = false);

// "default" or a probe file, decoded and validated, for a caller without a session.
Expected<LoadedProbe> read_loaded_probe(const std::string& probe, bool sanitize = false);

// "default" or a probe file, kept under the file's identity (file_key.hpp).
Expected<std::shared_ptr<const LoadedProbe>> session_probe(RenderSession& session, const std::string& probe,
                                                           bool sanitize = false);

// A probe decoded from memory (read_probe_memory's format hint), kept under `key`; a key
// already held returns its probe without decoding `bytes` again.
Expected<std::shared_ptr<const LoadedProbe>> add_probe(RenderSession& session, const std::string& key,
                                                       std::span<const uint8_t> bytes, const std::string& format_hint);

// The probe add_probe kept under `key`, or null: never added, or evicted since.
std::shared_ptr<const LoadedProbe> find_probe(RenderSession& session, const std::string& key);

}  // namespace pem::api
