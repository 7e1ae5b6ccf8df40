#include <cstdio>

#include "commands.hpp"
#include "status_map.hpp"

namespace pem::cli {

int fail(const Error& error) {
  std::fprintf(stderr, "pemrender: %s\n", error.message.c_str());
  return api::exit_code(error.code);
}

}  // namespace pem::cli
