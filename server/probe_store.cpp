#include "probe_store.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "cache/content_hash.hpp"
#include "image/image_io.hpp"
#include "session_probes.hpp"
#include "probe/probe_energy.hpp"
#include "upload_folder.hpp"

namespace pem::server {
namespace {

// The container by its magic bytes: Radiance files start "#?", OpenEXR 0x76 0x2f 0x31 0x01.
Expected<std::string> probe_extension(std::span<const uint8_t> bytes) {
  if (bytes.size() >= 2 && bytes[0] == '#' && bytes[1] == '?') return std::string(".hdr");
  if (bytes.size() >= 4 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 && bytes[3] == 0x01)
    return std::string(".exr");
  return make_error(ErrorCode::Unsupported, "not a Radiance .hdr (\"#?\") or OpenEXR file (magic 76 2f 31 01)");
}

nlohmann::json to_json(const ProbeRecord& r) {
  return {{"id", r.id}, {"width", r.width}, {"height", r.height}, {"peak", r.peak}, {"mean", r.mean},
          {"energy", r.energy}, {"notes", r.notes}, {"pixel_hash", r.pixel_hash}, {"file", r.file.filename().string()}};
}

std::shared_ptr<const ProbeRecord> from_json(const nlohmann::json& j, const std::filesystem::path& folder) {
  auto r = std::make_shared<ProbeRecord>();
  r->id = j.at("id").get<std::string>();
  r->width = j.at("width").get<uint32_t>();
  r->height = j.at("height").get<uint32_t>();
  r->peak = j.at("peak").get<double>();
  r->mean = j.at("mean").get<double>();
  r->energy = j.at("energy").get<std::array<double, 3>>();
  r->notes = j.at("notes").get<std::vector<std::string>>();
  r->pixel_hash = j.at("pixel_hash").get<std::string>();
  r->file = folder / j.at("file").get<std::string>();
  return r;
}

}  // namespace

std::shared_ptr<ProbeRecord> make_probe_record(const std::string& id, const api::LoadedProbe& probe,
                                               const std::filesystem::path& file) {
  auto r = std::make_shared<ProbeRecord>();
  r->id = id;
  r->width = probe.image.width;
  r->height = probe.image.height;
  r->peak = probe.info.peak_luminance;
  r->mean = probe.info.mean_luminance;
  const RadiantEnergy energy = probe_energy_cpu(probe.image);
  r->energy = {energy.x, energy.y, energy.z};
  r->pixel_hash = probe.pixel_hash.hex();
  r->notes = probe.notes;
  r->file = file;
  return r;
}

Expected<std::unique_ptr<ProbeStore>> ProbeStore::open(const std::filesystem::path& folder) {
  PEM_CHECK(open_upload_folder(folder));
  std::unique_ptr<ProbeStore> store(new ProbeStore(folder));
  store->records_.load(folder, [&](const nlohmann::json& json) { return from_json(json, folder); });
  return store;
}

Expected<StoredProbe> ProbeStore::put(std::span<const uint8_t> bytes, const ServiceLimits& limits) {
  const std::string id = content_hash(std::as_bytes(bytes)).hex();
  if (auto known = find(id)) return StoredProbe{known, false};
  PEM_TRY(extension, probe_extension(bytes));
  PEM_TRY(decoded, read_probe_memory(bytes, extension));
  if (uint64_t(decoded.image.width) * decoded.image.height > limits.probe_pixels)
    return make_error(ErrorCode::LimitExceeded, std::to_string(decoded.image.width) + "x" +
                                                    std::to_string(decoded.image.height) + " texels exceed the limit of " +
                                                    std::to_string(limits.probe_pixels));
  PEM_TRY(loaded, api::make_loaded_probe(std::move(decoded)));

  auto record = make_probe_record(id, loaded, folder_ / (id + extension));

  PEM_CHECK(api::write_file_atomically(record->file, bytes));
  PEM_CHECK(write_record(folder_, id, to_json(*record)));
  const auto [kept, inserted] = records_.insert(id, std::move(record));
  return StoredProbe{kept, inserted};
}

std::shared_ptr<const ProbeRecord> ProbeStore::find(const std::string& id) const { return records_.find(id); }

bool ProbeStore::remove(const std::string& id) {
  const auto record = records_.erase(id);
  if (!record) return false;
  std::error_code ec;
  std::filesystem::remove(folder_ / (id + ".json"), ec);
  std::filesystem::remove(record->file, ec);
  return true;
}

}  // namespace pem::server
