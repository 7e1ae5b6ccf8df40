#include <cstdio>
#include <map>
#include <string>

#include "shell.hpp"

namespace {

constexpr const char* kCommands =
    "commands:\n"
    "  serve     the HTTP rendering service (pemrender serve --help)\n"
    "  render    render a request to PNG and/or EXR (pemrender render --help)\n"
    "  batch     render a manifest of requests, or a folder of scenes from named views,\n"
    "            in one process (pemrender batch --help)\n"
    "  probe     inspect a probe: statistics and median-cut lights (pemrender probe --help)\n"
    "  diff      a render against a reference image as a CI gate: RMSE, PSNR, FLIP and a\n"
    "            pass/warn/fail exit code (pemrender diff --help)\n"
    "  check     render tests and compare each with its golden image; JUnit and HTML\n"
    "            reports (pemrender check --help)\n"
    "  devices   show the Vulkan device that would be chosen\n"
    "\n"
    "environment: PEM_DEVICE=<name substring> picks a device, PEM_VALIDATION=1 enables\n"
    "the Vulkan validation layer.";

}  // namespace

namespace pem::cli {

int pemrender_command(const Args& command_line) {
  using Command = int (*)(const Args&);
  const std::map<std::string, Command> commands{{"render", render_command}, {"batch", batch_command},
                                                {"probe", probe_command},   {"diff", diff_command},
                                                {"check", check_command},   {"serve", serve_command},
                                                {"devices", devices_command}};
  // A command's own --help and errors are its own: only what comes before one is parsed here.
  if (!command_line.empty())
    if (const auto found = commands.find(command_line[0]); found != commands.end())
      return found->second(Args(command_line.begin() + 1, command_line.end()));

  CLI::App app{"pemrender: a glTF scene and an HDR probe in, PNG or EXR out.", "pemrender"};
  std::string command;
  bool version = false;
  app.add_flag("--version", version, "print the version");
  app.add_option("command", command, "serve, render, batch, probe, diff, check, devices or help");
  app.footer(kCommands);
  if (auto done = parse_command_line(app, command_line)) return *done;
  if (version) {
    std::puts("pemrender " PEM_VERSION);
    return 0;
  }
  if (command == "help") {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  }
  if (!command.empty()) std::fprintf(stderr, "pemrender: unknown command '%s'\n", command.c_str());
  std::fputs(app.help().c_str(), stderr);
  return 64;
}

}  // namespace pem::cli
