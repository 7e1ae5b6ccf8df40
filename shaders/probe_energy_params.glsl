// The probe-energy passes' push constants; renderer/probe/probe_energy_params.hpp mirrors them.
struct ProbeEnergyRowsParams {
  uint width;
  uint height;
};
struct ProbeEnergyTotalParams {
  uint row_count;
};
