#pragma once
// How `pemrender batch` shows its progress: a bar redrawn in place on a terminal (done/
// total, rate, ETA, the item in hand), one plain line per item where stderr is not a
// terminal (logs, CI), or the JSON events of api/batch_events.hpp on stdout (--json).
// Failures are named with their reason in every style; a summary ends each.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "batch_runner.hpp"

namespace pem::cli {

enum class ProgressStyle { Bar, Lines, Json };

class BatchReporter {
 public:
  // Bar and Lines write to `text` (stderr), Json to `json` (stdout).
  BatchReporter(ProgressStyle style, std::FILE* text, std::FILE* json);
  void start(size_t total, uint32_t jobs);
  void event(const api::BatchEvent& event);
  void summary(const api::BatchCounts& counts);

 private:
  void draw_bar(const api::BatchCounts& counts);
  ProgressStyle style_;
  std::FILE* text_;
  std::FILE* json_;
  std::string current_;  // the output the bar names: the latest item started
};

}  // namespace pem::cli
