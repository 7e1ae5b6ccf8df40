#pragma once
// The process's resident memory, for the peak-memory column of bench_quality.
#include <cstdint>

namespace pem::bench {

struct PeakWindow {
  bool reset = false;      // the kernel's high-water mark was reset (/proc/self/clear_refs)
  uint64_t start_rss = 0;  // bytes resident when the window opened
};

// Opens a window: resets VmHWM to the current RSS where the kernel allows it.
PeakWindow open_peak_window();
// The increase of the resident peak during the window, in bytes: VmHWM - start RSS after
// a reset, else the growth of getrusage's lifetime maximum (0 when an earlier phase was
// higher, so a lower bound).
uint64_t peak_increase(const PeakWindow& window, uint64_t lifetime_peak_at_open);
// getrusage(RUSAGE_SELF).ru_maxrss in bytes.
uint64_t lifetime_peak_rss();

}  // namespace pem::bench
