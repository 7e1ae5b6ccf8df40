#pragma once
// The sweep's result files: quality.json (every point, the summaries, the front across the
// Lambert cases) and quality.md (the same as tables). scripts/plot_figures.py draws the
// figure from the JSON.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/expected.hpp"
#include "quality_summary.hpp"

namespace pem::bench {

nlohmann::json results_json(const Results& r);
std::string results_markdown(const Results& r);
// OUT/quality.json and OUT/quality.md.
Status write_results(const Results& r, const std::filesystem::path& out);

}  // namespace pem::bench
