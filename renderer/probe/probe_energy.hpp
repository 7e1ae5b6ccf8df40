#pragma once
// The solid-angle-weighted energy (RGB) of an equirectangular probe:
// sum over texels of radiance x texel solid angle (spec/conventions.md).
#include "core/expected.hpp"
#include "core/units.hpp"
#include "gpu/context.hpp"
#include "image/image.hpp"

namespace pem {

// Double-precision CPU sum; the reference the GPU result is checked against.
RadiantEnergy probe_energy_cpu(const Image& probe);

// Two compute passes on the device: per-row weighted sums, then their total.
Expected<RadiantEnergy> probe_energy_gpu(gpu::Context& ctx, const Image& probe);

}  // namespace pem
