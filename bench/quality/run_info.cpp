#include "run_info.hpp"

#include <ctime>
#include <fstream>
#include <thread>

#include <unistd.h>

#include "process_memory.hpp"

namespace pem::bench {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

nlohmann::json machine_info() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  std::string cpu;
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(colon + 2);
      break;
    }
  return {{"host", host}, {"cpu", cpu}, {"cores", std::thread::hardware_concurrency()}};
}

}  // namespace

RunInfo current_run_info(const gpu::Context& ctx) {
  RunInfo r;
  r.date = utc_now();
  r.machine = machine_info();
  r.device = {{"name", ctx.info().name}, {"type", ctx.info().type}};
  r.memory_method = open_peak_window().reset
                        ? "increase of the process's resident peak (VmHWM, reset through /proc/self/clear_refs) "
                          "over its resident size at the start of the point, cold and warm render together; host "
                          "memory only"
                        : "increase of getrusage's lifetime peak RSS during the point (0 where an earlier point "
                          "peaked higher: a lower bound); host memory only";
  return r;
}

}  // namespace pem::bench
