#pragma once
// Counters and latency histograms for GET /metrics, written in the Prometheus text
// exposition format (version 0.0.4). Gauges that belong to other parts (queue, caches,
// device) are sampled when the page is written.
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "cache/lru_cache.hpp"

namespace pem::server {

// Seconds; a render on a CPU rasteriser spans milliseconds to a minute.
inline constexpr std::array<double, 13> kLatencyBuckets{0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5,
                                                        1.0,   2.5,  5.0,   10.0, 30.0, 60.0};

struct Histogram {
  std::array<uint64_t, kLatencyBuckets.size()> counts{};  // per bucket, not cumulative
  uint64_t total = 0;
  double sum = 0.0;
  void observe(double seconds);
};

struct NamedCacheStats {
  std::string cache;
  CacheStats stats;
  uint64_t budget_bytes = 0;
};

struct Snapshot {
  size_t queue_depth = 0, queue_capacity = 0, renders_in_flight = 0;
  std::string device_name, device_type;
  uint64_t device_recreations = 0;
  std::vector<NamedCacheStats> caches;
  uint64_t resident_bytes = 0;
};

class Metrics {
 public:
  void count_request(const std::string& route, int status, double seconds);
  void observe_stage(const std::string& stage, double seconds);
  void count_refusal(const std::string& reason);  // queue_full, deadline, over_budget
  std::string exposition(const Snapshot& snapshot) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, uint64_t> requests_;
  std::map<std::string, Histogram> request_seconds_;
  std::map<std::string, Histogram> stage_seconds_;
  std::map<std::string, uint64_t> refusals_;
};

}  // namespace pem::server
