#pragma once
// The probe-energy passes' push constants, mirroring shaders/probe_energy_params.glsl field
// for field (std430 offsets, checked below).
#include <cstddef>
#include <cstdint>

namespace pem {

struct ProbeEnergyRowsParams {
  uint32_t width;
  uint32_t height;
};
static_assert(sizeof(ProbeEnergyRowsParams) == 8);
static_assert(offsetof(ProbeEnergyRowsParams, width) == 0);
static_assert(offsetof(ProbeEnergyRowsParams, height) == 4);

struct ProbeEnergyTotalParams {
  uint32_t row_count;
};
static_assert(sizeof(ProbeEnergyTotalParams) == 4);
static_assert(offsetof(ProbeEnergyTotalParams, row_count) == 0);

}  // namespace pem
