#include "flip_stats.hpp"

#include <algorithm>
#include <cmath>

namespace pem::api {

FlipStats flip_stats(const Image& map, const PixelMask& mask, const DiffThresholds& thresholds) {
  std::vector<double> wanted(std::begin(kReportedPercentiles), std::end(kReportedPercentiles));
  for (const auto& gate : thresholds.percentiles) wanted.push_back(gate.percentile);
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());

  std::vector<double> values;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) values.push_back(map.pixels[i * map.channels]);
  std::sort(values.begin(), values.end());

  FlipStats out;
  size_t above = 0;
  double sum = 0;
  for (double v : values) {
    sum += v;
    above += v > thresholds.pixel_threshold;
  }
  if (!values.empty()) {
    out.mean = sum / double(values.size());
    out.max = values.back();
    out.percent_above = 100.0 * double(above) / double(values.size());
  }
  for (double q : wanted) {
    double value = 0;
    if (!values.empty()) {
      const double rank = q / 100.0 * double(values.size() - 1);
      const size_t below = size_t(std::floor(rank));
      const size_t next = std::min(below + 1, values.size() - 1);
      value = values[below] + (rank - double(below)) * (values[next] - values[below]);
    }
    out.percentiles.push_back({q, value});
  }
  return out;
}

}  // namespace pem::api
