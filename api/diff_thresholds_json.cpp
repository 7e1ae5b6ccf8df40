#include <cmath>
#include <initializer_list>
#include <string>

#include <nlohmann/json.hpp>

#include "diff_gate.hpp"
#include "image_diff.hpp"

namespace pem::api {
namespace {

using nlohmann::json;

Error field_error(const std::string& path, const std::string& reason) {
  return make_error(ErrorCode::InvalidArgument, "thresholds" + path + ": " + reason);
}

// Strict: a misspelt key would otherwise leave its threshold silently at the default.
Status check_keys(const json& object, const std::string& path, std::initializer_list<const char*> known) {
  if (!object.is_object()) return field_error(path, "must be an object");
  for (const auto& item : object.items()) {
    bool found = false;
    for (const char* k : known) found = found || item.key() == k;
    if (!found) return field_error(path + "." + item.key(), "unknown key");
  }
  return ok_status();
}

Expected<double> number(const json& v, const std::string& path) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) return field_error(path, "must be a finite number");
  return v.get<double>();
}

// A key that may be null to turn its threshold off.
Status optional_number(const json& object, const char* key, std::optional<double>& out) {
  if (!object.contains(key)) return ok_status();
  const json& v = object.at(key);
  if (v.is_null()) {
    out.reset();
    return ok_status();
  }
  PEM_TRY(d, number(v, std::string(".") + key));
  out = d;
  return ok_status();
}

Expected<std::vector<PercentileGate>> percentile_gates(const json& v) {
  if (!v.is_array()) return field_error(".percentiles", "must be an array");
  std::vector<PercentileGate> gates;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string path = ".percentiles[" + std::to_string(i) + "]";
    PEM_CHECK(check_keys(v[i], path, {"percentile", "max"}));
    if (!v[i].contains("percentile") || !v[i].contains("max"))
      return field_error(path, "needs \"percentile\" and \"max\"");
    PEM_TRY(q, number(v[i].at("percentile"), path + ".percentile"));
    PEM_TRY(t, number(v[i].at("max"), path + ".max"));
    gates.push_back({q, t});
  }
  return gates;
}

}  // namespace

Expected<DiffThresholds> parse_diff_thresholds(const json& j) {
  PEM_CHECK(check_keys(j, "", {"fail", "warn", "fail_percent", "pixel_threshold", "percentiles"}));
  DiffThresholds t;
  PEM_CHECK(optional_number(j, "fail", t.fail_mean));
  PEM_CHECK(optional_number(j, "warn", t.warn_mean));
  PEM_CHECK(optional_number(j, "fail_percent", t.fail_percent));
  if (j.contains("pixel_threshold")) {
    PEM_TRY(d, number(j.at("pixel_threshold"), ".pixel_threshold"));
    t.pixel_threshold = d;
  }
  if (j.contains("percentiles")) {
    PEM_TRY(gates, percentile_gates(j.at("percentiles")));
    t.percentiles = std::move(gates);
  }
  PEM_CHECK(validate_diff_thresholds(t));
  return t;
}

}  // namespace pem::api
