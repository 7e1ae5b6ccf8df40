#pragma once
// The Pareto front of (time, error) points: those that no other point beats on both.
#include <cstddef>
#include <vector>

namespace pem::bench {

struct TimeError {
  double time = 0;   // seconds
  double error = 0;  // relative RMSE
};

// Indices of the points on the lower-left front, in order of increasing time (and so of
// strictly decreasing error): a point is on it when every faster-or-equal point has a
// higher error. Points with a non-finite or non-positive coordinate are left out.
std::vector<size_t> pareto_front(const std::vector<TimeError>& points);

}  // namespace pem::bench
