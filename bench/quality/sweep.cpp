#include "sweep.hpp"

namespace pem::bench {

std::optional<Sweep> named_sweep(const std::string& name) {
  if (name == "full") return Sweep{name, {1, 4, 16, 64, 128, 256}, {256, 512, 1024, 2048}, {16, 64, 256, 1024}, {PemFilter::Fast, PemFilter::Exact}};
  if (name == "quick") return Sweep{name, {4, 16, 64, 128}, {512, 1024}, {16, 64, 256}, {PemFilter::Fast}};
  if (name == "small") return Sweep{name, {2}, {256}, {4, 16}, {PemFilter::Fast}};
  return std::nullopt;
}

std::vector<std::string> sweep_names() { return {"full", "quick", "small"}; }

}  // namespace pem::bench
