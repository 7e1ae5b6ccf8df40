#pragma once
// Numbers in the benchmarks' Markdown tables.
#include <string>

namespace pem::bench {

// `v` printed with `format` (one printf conversion of a double); "–" where it is NaN or
// infinite, so a failed point leaves a readable gap.
std::string fmt(const char* format, double v);

}  // namespace pem::bench
