#include "process_memory.hpp"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace pem::bench {
namespace {

// A "Name:   1234 kB" line of /proc/self/status, in bytes; 0 when absent.
uint64_t status_field(const std::string& name) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(name + ":", 0) == 0) {
      std::istringstream fields(line.substr(name.size() + 1));
      uint64_t kb = 0;
      fields >> kb;
      return kb * 1024;
    }
  return 0;
}

}  // namespace

uint64_t lifetime_peak_rss() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024;
}

PeakWindow open_peak_window() {
  PeakWindow w;
  {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
    clear.flush();
    w.reset = bool(clear);
  }
  w.start_rss = status_field("VmRSS");
  // A reset that did not take leaves VmHWM above the current RSS.
  if (w.reset && status_field("VmHWM") > w.start_rss + (uint64_t(4) << 20)) w.reset = false;
  return w;
}

uint64_t peak_increase(const PeakWindow& window, uint64_t lifetime_peak_at_open) {
  if (window.reset) {
    const uint64_t hwm = status_field("VmHWM");
    return hwm > window.start_rss ? hwm - window.start_rss : 0;
  }
  const uint64_t now = lifetime_peak_rss();
  return now > lifetime_peak_at_open ? now - lifetime_peak_at_open : 0;
}

}  // namespace pem::bench
