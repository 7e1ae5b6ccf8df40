#include "markdown_number.hpp"

#include <cmath>
#include <cstdio>

namespace pem::bench {

std::string fmt(const char* format, double v) {
  if (!std::isfinite(v)) return "–";
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

}  // namespace pem::bench
