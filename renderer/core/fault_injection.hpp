#pragma once
// Faults on purpose, for the tests that show the service survives what lavapipe and a healthy
// disk never do. PEM_FAULT_INJECT=<fault>:<N> makes the N-th occurrence in the process of that
// one fault point fail (docs/reliability.md, "Faults"):
//   device_lost:N         the N-th GPU submission returns VK_ERROR_DEVICE_LOST
//   fence_timeout:N       the N-th GPU submission's fence never signals in time
//   cache_write_kill:N    the N-th disk-cache write SIGKILLs the process half way through
//   cache_write_enospc:N  the N-th disk-cache write fails as on a full disk (ENOSPC)
// Unset (or unreadable), nothing is injected and each check is a comparison of a static.
#include <string>

namespace pem {

enum class Fault { DeviceLost, FenceTimeout, CacheWriteKill, CacheWriteEnospc };

// True exactly once: at the N-th call for the fault PEM_FAULT_INJECT names.
bool inject_fault(Fault fault);
// "device_lost:3" when a fault is armed, else empty: the service logs it at start.
std::string armed_fault();

}  // namespace pem
