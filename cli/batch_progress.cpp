#include "batch_progress.hpp"

#include <cmath>

#include "batch_events.hpp"

namespace pem::cli {
namespace {

using api::BatchEventKind;

std::string clock_text(double seconds) {
  const auto s = long(std::lround(seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

// "line 4 (/out/a.png)", or the output alone where the label is its name.
std::string item_text(const api::BatchItem& item) {
  if (item.output.stem() == item.label) return item.output.string();
  return item.label + " (" + item.output.string() + ")";
}

}  // namespace

BatchReporter::BatchReporter(ProgressStyle style, std::FILE* text, std::FILE* json)
    : style_(style), text_(text), json_(json) {}

void BatchReporter::start(size_t total, uint32_t jobs) {
  if (style_ == ProgressStyle::Json) {
    std::fprintf(json_, "%s\n", api::batch_start_json(total, jobs).dump().c_str());
    std::fflush(json_);
    return;
  }
  std::fprintf(text_, "pemrender: batch of %zu items, %u at a time\n", total, jobs);
}

void BatchReporter::draw_bar(const api::BatchCounts& c) {
  constexpr int kWidth = 24;
  const size_t finished = c.finished();
  const int filled = c.total ? int(kWidth * finished / c.total) : kWidth;
  // The rate of rendered items: skipped ones take no time and would flatter the ETA.
  const size_t rendered = c.done + c.failed;
  const double rate = c.seconds > 0 ? double(rendered) / c.seconds : 0.0;
  const std::string eta = rate > 0 ? clock_text(double(c.total - finished) / rate) : "-:--";
  std::fprintf(text_, "\r[%s%s] %zu/%zu  %.2f/s  ETA %s  %s\x1b[K", std::string(size_t(filled), '#').c_str(),
               std::string(size_t(kWidth - filled), '-').c_str(), finished, c.total, rate, eta.c_str(),
               current_.c_str());
  std::fflush(text_);
}

void BatchReporter::event(const api::BatchEvent& e) {
  for (const auto& m : e.validation)
    std::fprintf(text_, "%spemrender: Vulkan validation %s: %s\n", style_ == ProgressStyle::Bar ? "\r\x1b[K" : "",
                 m.severity.c_str(), m.text.c_str());
  if (style_ == ProgressStyle::Json) {
    std::fprintf(json_, "%s\n", api::batch_event_json(e).dump().c_str());
    std::fflush(json_);
    return;
  }
  const std::string position = "[" + std::to_string(e.counts.finished()) + "/" + std::to_string(e.counts.total) + "]";
  const std::string failure =
      e.error ? "pemrender: " + position + " failed " + item_text(*e.item) + ": " + e.error->message : "";
  if (style_ == ProgressStyle::Bar) {
    if (e.kind == BatchEventKind::Started) current_ = e.item->output.filename().string();
    // A failure stays on the screen above the bar.
    if (!failure.empty()) std::fprintf(text_, "\r\x1b[K%s\n", failure.c_str());
    return draw_bar(e.counts);
  }
  if (e.kind == BatchEventKind::Done)
    std::fprintf(text_, "pemrender: %s done %s (%.2f s)\n", position.c_str(), item_text(*e.item).c_str(),
                 e.item_seconds);
  else if (e.kind == BatchEventKind::Skipped)
    std::fprintf(text_, "pemrender: %s skipped %s: up to date\n", position.c_str(), item_text(*e.item).c_str());
  else if (e.kind == BatchEventKind::Failed)
    std::fprintf(text_, "%s\n", failure.c_str());
}

void BatchReporter::summary(const api::BatchCounts& c) {
  if (style_ == ProgressStyle::Json) {
    std::fprintf(json_, "%s\n", api::batch_summary_json(c).dump().c_str());
    std::fflush(json_);
    return;
  }
  if (style_ == ProgressStyle::Bar) std::fputs("\r\x1b[K", text_);
  std::fprintf(text_, "pemrender: batch: %zu done, %zu failed, %zu skipped of %zu in %.1f s\n", c.done, c.failed,
               c.skipped, c.total, c.seconds);
}

}  // namespace pem::cli
