#pragma once
// Probes clients uploaded, by content id (the hash of the file's bytes, so the same bytes
// always get the same id). Each is decoded and validated once, at upload; its file and
// figures are kept in the upload folder, so a restarted service still knows it.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "record_index.hpp"
#include "render_session.hpp"
#include "service_options.hpp"

namespace pem::server {

struct ProbeRecord {
  std::string id;
  uint32_t width = 0, height = 0;
  double peak = 0.0, mean = 0.0;      // luminance: max texel, solid-angle-weighted mean
  std::array<double, 3> energy{};     // RGB radiant energy over the sphere
  std::vector<std::string> notes;     // what decoding and validation did to it
  std::string pixel_hash;             // of the validated pixels: what keys its PEM stacks
  std::filesystem::path file;         // where the service keeps its bytes
};

// The record of a decoded, validated probe kept at `file`.
std::shared_ptr<ProbeRecord> make_probe_record(const std::string& id, const api::LoadedProbe& probe,
                                               const std::filesystem::path& file);

struct StoredProbe {
  std::shared_ptr<const ProbeRecord> record;
  bool created = false;  // false: the same bytes were uploaded before
};

class ProbeStore {
 public:
  // Reads back the probes a previous run left in `folder`.
  static Expected<std::unique_ptr<ProbeStore>> open(const std::filesystem::path& folder);

  // Unreadable or invalid bytes: InvalidArgument/Unsupported naming the reason (the NaN
  // texel, the bad header); more texels than the limit: LimitExceeded.
  Expected<StoredProbe> put(std::span<const uint8_t> bytes, const ServiceLimits& limits);
  std::shared_ptr<const ProbeRecord> find(const std::string& id) const;
  size_t count() const { return records_.size(); }  // the uploads it holds
  bool remove(const std::string& id);

 private:
  explicit ProbeStore(std::filesystem::path folder) : folder_(std::move(folder)) {}
  std::filesystem::path folder_;
  RecordIndex<ProbeRecord> records_;
};

}  // namespace pem::server
