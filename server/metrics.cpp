#include "metrics.hpp"

#include <cstdio>
#include <sstream>

namespace pem::server {
namespace {

// Label values escape backslash, double quote and newline (the exposition format's rule).
std::string label(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

void write_histogram(std::ostringstream& out, const std::string& name, const std::string& key,
                     const std::string& value, const Histogram& h) {
  uint64_t cumulative = 0;
  for (size_t i = 0; i < kLatencyBuckets.size(); ++i) {
    cumulative += h.counts[i];
    out << name << "_bucket{" << key << "=\"" << label(value) << "\",le=\"" << number(kLatencyBuckets[i]) << "\"} "
        << cumulative << "\n";
  }
  out << name << "_bucket{" << key << "=\"" << label(value) << "\",le=\"+Inf\"} " << h.total << "\n";
  out << name << "_sum{" << key << "=\"" << label(value) << "\"} " << number(h.sum) << "\n";
  out << name << "_count{" << key << "=\"" << label(value) << "\"} " << h.total << "\n";
}

void header(std::ostringstream& out, const char* name, const char* type, const char* help) {
  out << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
}

}  // namespace

void Histogram::observe(double seconds) {
  size_t i = 0;
  while (i < kLatencyBuckets.size() && seconds > kLatencyBuckets[i]) ++i;
  if (i < kLatencyBuckets.size()) ++counts[i];
  ++total;
  sum += seconds;
}

void Metrics::count_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  request_seconds_[route].observe(seconds);
}

void Metrics::observe_stage(const std::string& stage, double seconds) {
  std::lock_guard lock(mutex_);
  stage_seconds_[stage].observe(seconds);
}

void Metrics::count_refusal(const std::string& reason) {
  std::lock_guard lock(mutex_);
  ++refusals_[reason];
}

std::string Metrics::exposition(const Snapshot& s) const {
  std::ostringstream out;
  {
    std::lock_guard lock(mutex_);
    header(out, "pemrender_http_requests_total", "counter", "HTTP requests answered, by route and status.");
    for (const auto& [key, n] : requests_)
      out << "pemrender_http_requests_total{route=\"" << label(key.first) << "\",status=\"" << key.second << "\"} " << n
          << "\n";
    header(out, "pemrender_http_request_duration_seconds", "histogram", "Time from request to response, by route.");
    for (const auto& [route, h] : request_seconds_)
      write_histogram(out, "pemrender_http_request_duration_seconds", "route", route, h);
    header(out, "pemrender_render_stage_duration_seconds", "histogram",
           "Time of each render stage (queue, probe, lighting, shadow maps, shading, encode, ...).");
    for (const auto& [stage, h] : stage_seconds_)
      write_histogram(out, "pemrender_render_stage_duration_seconds", "stage", stage, h);
    header(out, "pemrender_refusals_total", "counter", "Work refused before it started, by reason.");
    for (const auto& [reason, n] : refusals_)
      out << "pemrender_refusals_total{reason=\"" << label(reason) << "\"} " << n << "\n";
  }
  header(out, "pemrender_queue_depth", "gauge", "Renders waiting to start.");
  out << "pemrender_queue_depth " << s.queue_depth << "\n";
  header(out, "pemrender_queue_capacity", "gauge", "Renders that may wait before new ones get 429.");
  out << "pemrender_queue_capacity " << s.queue_capacity << "\n";
  header(out, "pemrender_renders_in_flight", "gauge", "Renders running now.");
  out << "pemrender_renders_in_flight " << s.renders_in_flight << "\n";
  header(out, "pemrender_device_info", "gauge", "The Vulkan device the service renders on.");
  out << "pemrender_device_info{name=\"" << label(s.device_name) << "\",type=\"" << label(s.device_type) << "\"} 1\n";
  header(out, "pemrender_device_recreations_total", "counter",
         "Times the device was reopened after it was lost or a submission timed out.");
  out << "pemrender_device_recreations_total " << s.device_recreations << "\n";
  header(out, "pemrender_process_resident_bytes", "gauge", "Resident memory of the process.");
  out << "pemrender_process_resident_bytes " << s.resident_bytes << "\n";

  struct Series {
    const char* name;
    const char* type;
    const char* help;
    uint64_t (*value)(const NamedCacheStats&);
  };
  const Series series[] = {
      {"pemrender_cache_hits_total", "counter", "Lookups served from memory.",
       [](const NamedCacheStats& c) { return c.stats.hits; }},
      {"pemrender_cache_misses_total", "counter", "Lookups not served from memory.",
       [](const NamedCacheStats& c) { return c.stats.misses; }},
      {"pemrender_cache_builds_total", "counter", "Values built (a PEM stack build for the lighting cache).",
       [](const NamedCacheStats& c) { return c.stats.builds; }},
      {"pemrender_cache_disk_hits_total", "counter", "Values read from the disk tier instead of built.",
       [](const NamedCacheStats& c) { return c.stats.disk_hits; }},
      {"pemrender_cache_disk_errors_total", "counter", "Disk-tier reads or writes that failed.",
       [](const NamedCacheStats& c) { return c.stats.disk_errors; }},
      {"pemrender_cache_disk_write_failures_total", "counter",
       "Disk-tier writes that failed (a full disk); the value was served all the same.",
       [](const NamedCacheStats& c) { return c.stats.disk_write_failures; }},
      {"pemrender_cache_disk_rejects_total", "counter",
       "Disk-tier files found truncated or corrupt (removed and rebuilt, never used).",
       [](const NamedCacheStats& c) { return c.stats.disk_rejects; }},
      {"pemrender_cache_evictions_total", "counter", "Entries dropped to stay within the budget.",
       [](const NamedCacheStats& c) { return c.stats.evictions; }},
      {"pemrender_cache_bytes", "gauge", "Bytes held.", [](const NamedCacheStats& c) { return c.stats.bytes; }},
      {"pemrender_cache_entries", "gauge", "Entries held.", [](const NamedCacheStats& c) { return c.stats.entries; }},
      {"pemrender_cache_budget_bytes", "gauge", "Bytes the cache may hold.",
       [](const NamedCacheStats& c) { return c.budget_bytes; }},
  };
  for (const Series& m : series) {
    header(out, m.name, m.type, m.help);
    for (const NamedCacheStats& c : s.caches) out << m.name << "{cache=\"" << label(c.cache) << "\"} " << m.value(c) << "\n";
  }
  return out.str();
}

}  // namespace pem::server
