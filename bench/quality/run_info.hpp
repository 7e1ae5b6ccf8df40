#pragma once
// When, where and on which device a benchmark ran, and how it measured memory: the header
// of every result file.
#include <string>

#include <nlohmann/json.hpp>

#include "gpu/context.hpp"

namespace pem::bench {

struct RunInfo {
  std::string date;             // UTC, ISO 8601
  nlohmann::json machine;       // host, cpu, cores
  nlohmann::json device;        // name, type
  std::string memory_method;    // what the peak-memory numbers are
};

RunInfo current_run_info(const gpu::Context& ctx);

}  // namespace pem::bench
