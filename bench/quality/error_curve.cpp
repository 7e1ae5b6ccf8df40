#include "error_curve.hpp"

#include <algorithm>
#include <cmath>

namespace pem::bench {

std::optional<TimeAtError> time_at_error(const std::vector<TimeError>& curve, double error) {
  if (curve.empty() || !(error > 0)) return std::nullopt;
  if (curve.front().error <= error) return TimeAtError{TimeAtError::Kind::AtMost, curve.front().time};
  for (size_t i = 0; i + 1 < curve.size(); ++i) {
    const TimeError& a = curve[i];
    const TimeError& b = curve[i + 1];
    if (!(a.error > error && b.error <= error)) continue;
    if (!(a.time > 0 && b.time > 0 && b.error > 0)) return TimeAtError{TimeAtError::Kind::Interpolated, b.time};
    const double f = (std::log(error) - std::log(a.error)) / (std::log(b.error) - std::log(a.error));
    return TimeAtError{TimeAtError::Kind::Interpolated, std::exp(std::log(a.time) + f * (std::log(b.time) - std::log(a.time)))};
  }
  double slowest = 0;
  for (const auto& p : curve) slowest = std::max(slowest, p.time);
  return TimeAtError{TimeAtError::Kind::NotReached, slowest};
}

}  // namespace pem::bench
