#pragma once
// How long a renderer whose error falls with time (the reference tracer over its sample
// counts) takes to reach a given error, read off its measured curve log-log.
#include <optional>
#include <vector>

#include "pareto_front.hpp"

namespace pem::bench {

struct TimeAtError {
  enum class Kind {
    Interpolated,  // the curve crosses the error between two measured points
    AtMost,        // its fastest point is already at or below it: the time is an upper bound
    NotReached,    // no point gets that low: the time (of the slowest point) is a lower bound
  };
  Kind kind = Kind::NotReached;
  double time = 0;  // seconds
};

// `curve` in the order of increasing effort (samples); the first crossing of `error` is
// taken, with log time linear in log error between the two points around it. nullopt
// when the curve is empty or `error` is not positive.
std::optional<TimeAtError> time_at_error(const std::vector<TimeError>& curve, double error);

}  // namespace pem::bench
