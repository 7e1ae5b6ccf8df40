#include "pareto_front.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pem::bench {

std::vector<size_t> pareto_front(const std::vector<TimeError>& points) {
  std::vector<size_t> order;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (std::isfinite(p.time) && std::isfinite(p.error) && p.time > 0 && p.error > 0) order.push_back(i);
  }
  // By time, ties by error, so of equally fast points only the most accurate can qualify.
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (points[a].time != points[b].time) return points[a].time < points[b].time;
    if (points[a].error != points[b].error) return points[a].error < points[b].error;
    return a < b;
  });
  std::vector<size_t> front;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i : order)
    if (points[i].error < best) {
      best = points[i].error;
      front.push_back(i);
    }
  return front;
}

}  // namespace pem::bench
