#pragma once
// The plan of a GPU PEM build: which levels run, and every footprint with its place (in
// floats) in the buffer that holds it. Planning touches no device.
#include <cstdint>
#include <vector>

#include "core/expected.hpp"
#include "image/image.hpp"
#include "pem/pem_levels.hpp"
#include "pem/pem_stack.hpp"
#include "probe/median_cut.hpp"

namespace pem {

// A stored footprint: where it lives (in floats) in its buffer.
struct Placed {
  TexelRect fp;
  uint32_t offset = 0;
  bool valid = false;
};

struct PemBuildPlan {
  PemBuildParams params;  // the effective ones
  PemLayout layout;
  std::vector<bool> needed;    // the levels asked for
  std::vector<bool> computed;  // the levels that run: the needed ones and what they are made from
  size_t lambert = 0;          // the Lambert level's index (the last)
  size_t deepest_pyramid = 0;  // fast: the deepest pyramid level that runs
  uint32_t factor = 0;         // probe texels per level-0 texel along each axis
  uint32_t base_w = 0, base_h = 0;
  bool fast = false;
  std::vector<PemFastTables> tables;  // fast: per pyramid level
  PemFastTables prefilter_tables;
  // `placed`: every computed level of every stack; `pre_placed`: the prefiltered level 0s;
  // `down_placed`: the downsampled input of one level at a time (per level, per stack).
  std::vector<std::vector<Placed>> placed;
  std::vector<Placed> pre_placed;
  std::vector<std::vector<Placed>> down_placed;
  uint64_t levels_floats = 0, pre_floats = 0, down_floats = 0;
};

// Unsupported where level 0 would box too many probe texels per texel.
Expected<PemBuildPlan> plan_pem_build(const Image& probe, const std::vector<Light>& lights,
                                      const PemBuildParams& requested);

}  // namespace pem
