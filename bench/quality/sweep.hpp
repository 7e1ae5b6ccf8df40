#pragma once
// The sweeps bench_quality can run: which PEM settings and tracer sample counts each case
// is rendered at.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pem/pem_levels.hpp"

namespace pem::bench {

struct Sweep {
  std::string name;
  std::vector<uint32_t> lights, maps, samples;  // lights, shadow-map sizes, tracer samples
  std::vector<PemFilter> filters;
};

// "full", "quick" or "small" (the smallest sweep with every kind of point, for tests and
// smoke runs); nullopt for any other name.
std::optional<Sweep> named_sweep(const std::string& name);
std::vector<std::string> sweep_names();

}  // namespace pem::bench
