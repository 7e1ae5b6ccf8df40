#pragma once
// bench_quality --materials: a case rendered with its scene's own materials. There is no
// independent image of those, so the truth is the reference tracer integrating glTF's BRDF
// at many samples, with a seed of its own: the sweep's tracer points (the default seed)
// are then independent estimates of it and their error falls to its noise, not to zero.
#include <cstdint>
#include <filesystem>

#include "core/expected.hpp"
#include "quality_case.hpp"

namespace pem::bench {

inline constexpr uint32_t kTruthSeed = 2;

// Drops the case's material override, traces its truth at `samples` per pixel and writes
// it to OUT/truth/NAME.exr, which becomes the case's reference.
Status use_own_materials(Case& c, uint32_t samples, const std::filesystem::path& out);

}  // namespace pem::bench
