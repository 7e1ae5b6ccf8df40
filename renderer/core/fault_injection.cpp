#include "core/fault_injection.hpp"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>

namespace pem {
namespace {

struct Plan {
  Fault fault;
  uint64_t at;
  std::string text;
};

std::optional<Plan> read_plan() {
  const char* value = std::getenv("PEM_FAULT_INJECT");
  if (!value) return std::nullopt;
  const std::string_view text = value;
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  const std::string_view name = text.substr(0, colon);
  std::optional<Fault> fault;
  if (name == "device_lost") fault = Fault::DeviceLost;
  if (name == "fence_timeout") fault = Fault::FenceTimeout;
  if (name == "cache_write_kill") fault = Fault::CacheWriteKill;
  if (name == "cache_write_enospc") fault = Fault::CacheWriteEnospc;
  const std::string count(text.substr(colon + 1));
  char* end = nullptr;
  const unsigned long long at = std::strtoull(count.c_str(), &end, 10);
  if (!fault || count.empty() || *end != '\0' || at == 0) return std::nullopt;
  return Plan{*fault, at, std::string(text)};
}

const std::optional<Plan>& plan() {
  static const std::optional<Plan> armed = read_plan();
  return armed;
}

}  // namespace

bool inject_fault(Fault fault) {
  static std::atomic<uint64_t> occurrences{0};
  const std::optional<Plan>& p = plan();
  return p && p->fault == fault && occurrences.fetch_add(1) + 1 == p->at;
}

std::string armed_fault() { return plan() ? plan()->text : std::string(); }

}  // namespace pem
