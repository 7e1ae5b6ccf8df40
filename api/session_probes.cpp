#include "session_probes.hpp"

#include "file_key.hpp"
#include "probe/probe_validation.hpp"
#include "scene_inputs.hpp"

namespace pem::api {
namespace {

using Built = Expected<std::pair<std::shared_ptr<const LoadedProbe>, size_t>>;

Built charged(Expected<LoadedProbe> loaded) {
  if (!loaded.ok()) return loaded.error();
  const size_t bytes = loaded->image.pixels.size() * sizeof(float);
  return std::pair<std::shared_ptr<const LoadedProbe>, size_t>(
      std::make_shared<const LoadedProbe>(std::move(loaded).value()), bytes);
}

// Caller-chosen keys live apart from file identities, so no name can alias a file.
std::string memory_key(const std::string& key) { return "probe/memory/" + key; }

}  // namespace

Expected<LoadedProbe> make_loaded_probe(DecodedProbe decoded, bool sanitize) {
  LoadedProbe loaded;
  loaded.info = std::move(decoded.info);
  ProbeValidationOptions options;
  options.sanitize_non_finite = sanitize;
  PEM_TRY(valid, validate_probe(std::move(decoded.image), options));
  loaded.image = std::move(valid.image);
  loaded.report = valid.report;
  loaded.notes = loaded.info.notes;
  if (valid.report.negative_clamped > 0)
    loaded.notes.push_back(std::to_string(valid.report.negative_clamped) + " negative probe values clamped to 0");
  loaded.pixel_hash = hash_probe_pixels(loaded.image);
  return loaded;
}

Expected<LoadedProbe> read_loaded_probe(const std::string& probe, bool sanitize) {
  PEM_TRY(decoded, load_probe(probe));
  return make_loaded_probe(std::move(decoded), sanitize);
}

Expected<std::shared_ptr<const LoadedProbe>> session_probe(RenderSession& session, const std::string& probe,
                                                           bool sanitize) {
  const std::string key = std::string("probe/") + (sanitize ? "sanitized/" : "") + file_key(probe);
  return session.probes().get_or_build(key, [&]() -> Built {
    return charged(read_loaded_probe(probe, sanitize));
  });
}

Expected<std::shared_ptr<const LoadedProbe>> add_probe(RenderSession& session, const std::string& key,
                                                       std::span<const uint8_t> bytes, const std::string& format_hint) {
  return session.probes().get_or_build(memory_key(key), [&]() -> Built {
    PEM_TRY(decoded, read_probe_memory(bytes, format_hint));
    return charged(make_loaded_probe(std::move(decoded)));
  });
}

std::shared_ptr<const LoadedProbe> find_probe(RenderSession& session, const std::string& key) {
  return session.probes().find(memory_key(key));
}

}  // namespace pem::api
