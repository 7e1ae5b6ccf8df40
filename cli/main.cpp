#include <cstdio>
#include <string>

#include "commands.hpp"

namespace {

void usage(std::FILE* out) {
  std::fputs(
      "usage: pemrender <command> [options]\n"
      "\n"
      "commands:\n"
      "  serve     the HTTP rendering service (pemrender serve --help)\n"
      "  render    render a request to PNG and/or EXR (pemrender render --help)\n"
      "  probe     inspect a probe: statistics and median-cut lights (pemrender probe --help)\n"
      "  diff      relative RMSE and mean FLIP of a render against a reference image, over\n"
      "            covered pixels (pemrender diff --help)\n"
      "  devices   show the Vulkan device that would be chosen\n"
      "\n"
      "environment: PEM_DEVICE=<name substring> picks a device, PEM_VALIDATION=1 enables\n"
      "the Vulkan validation layer.\n",
      out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 64;
  }
  const std::string command = argv[1];
  const pem::cli::Args args(argv + 2, argv + argc);
  if (command == "render") return pem::cli::render_command(args);
  if (command == "devices") return pem::cli::devices_command(args);
  if (command == "probe") return pem::cli::probe_command(args);
  if (command == "diff") return pem::cli::diff_command(args);
  if (command == "serve") return pem::cli::serve_command(args);
  if (command == "--help" || command == "-h" || command == "help") {
    usage(stdout);
    return 0;
  }
  if (command == "--version") {
    std::puts("pemrender " PEM_VERSION);
    return 0;
  }
  std::fprintf(stderr, "pemrender: unknown command '%s'\n", command.c_str());
  usage(stderr);
  return 64;
}
