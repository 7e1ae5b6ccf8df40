#pragma once
// bench_quality's command line.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "decomposition.hpp"
#include "sweep.hpp"

namespace pem::bench {

struct QualityOptions {
  std::filesystem::path cases = "../shared/reference/cases";
  std::filesystem::path out = "bench-quality";
  Sweep sweep = *named_sweep("full");
  std::vector<std::string> only;  // case names; empty: every case
  std::string device;             // a device name substring; empty: the environment's choice
  bool decompose = false;
  bool materials = false;          // the scenes' own materials against the glTF tracer
  uint32_t truth_samples = 2048;   // --materials: the truth's samples per pixel
  DecompositionOptions decomposition;
};

struct ParsedOptions {
  QualityOptions options;
  // Set when the program should stop with it: 0 after --help, 64 after a usage error (both
  // already printed).
  std::optional<int> exit_code;
};

ParsedOptions parse_quality_options(int argc, char** argv);

}  // namespace pem::bench
